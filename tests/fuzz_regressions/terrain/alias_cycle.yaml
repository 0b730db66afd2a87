generator: &a {generator: *a}

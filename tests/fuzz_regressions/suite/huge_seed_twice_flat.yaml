name: s
seed: 18446744073709551616
terrains: [flat, flat]
policies: [contact_ref]

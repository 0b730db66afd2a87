name: x
[generator]: flat

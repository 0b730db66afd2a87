name: s
terrains: [flat]
policies: {? [a]: b}

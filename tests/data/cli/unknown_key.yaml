name: bad
blades: 3
colour: red

version: 1
render: {max_depth: 3, samples: 4}
lights: [{type: point, position: [0, 5, 5]}]
objects: [{type: sphere}]

# A key given twice in one mapping.
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 3, 5]}]
objects: [{type: sphere, radius: 1, radius: 2}]

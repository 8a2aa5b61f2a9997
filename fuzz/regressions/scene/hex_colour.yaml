# A colour as a string.
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 3, 5]}]
objects: [{type: sphere, material: {color: '#ff0000'}}, {type: sphere, material: {color: '#ff'}}]

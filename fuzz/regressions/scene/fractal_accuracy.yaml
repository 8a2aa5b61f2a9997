# A marching tolerance below double precision (once never finished).
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 3, 5]}]
objects: [{type: julia, c: [-0.2, 0.6, 0.2, 0], accuracy: 1e-14}]

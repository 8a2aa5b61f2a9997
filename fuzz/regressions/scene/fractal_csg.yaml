# A fractal inside CSG (once walked its whole interior a tolerance at a time).
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 3, 5]}]
objects: [{type: difference, children: [{type: mandelbulb, accuracy: 1e-7}, {type: box, min: [0, -2, -2], max: [2, 2, 2]}]}]

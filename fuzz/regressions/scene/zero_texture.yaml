# An image texture of 0x0 pixels (once SIGFPE in the lookup).
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 3, 5]}]
materials: {m: {color: {type: image, file: ../tests/data/zero.hdr}}}
objects: [{type: sphere, material: m}]

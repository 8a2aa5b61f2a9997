# Fractals by distance-estimated ray marching: a quaternion Julia set (a 3D slice of a 4D
# set) and the Mandelbulb (power 8), each with shadows and a glossy coat.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 1.6, 5.2], look_at: [0, 0.9, 0], fov: 45}
render: {ambient: 1, background: [0.12, 0.13, 0.18], antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: {type: checker, a: 0.6, b: 0.3, scale: 0.5}, ambient: 0.15}
  bone: {color: [0.9, 0.85, 0.75], specular: 0.5, shininess: 60, ambient: 0.2}
  copper: {color: [0.85, 0.45, 0.25], specular: 0.6, shininess: 80, reflect: 0.15, ambient: 0.2}
lights:
  - {type: point, position: [2, 5, 5], intensity: 1}
  - {type: directional, direction: [1, -0.5, -1], intensity: 0.3}
objects:
  - {type: plane, material: floor}
  - {type: julia, c: [-0.2, 0.6, 0.2, 0.0], iterations: 12, slice: 0, accuracy: 1e-4, material: bone,
     transform: [{scale: 0.75}, {rotate_y: 30}, {translate: [-1.2, 1.0, 0]}]}
  - {type: mandelbulb, power: 8, iterations: 10, accuracy: 1e-4, material: copper,
     transform: [{rotate_x: -90}, {scale: 0.8}, {translate: [1.2, 1.0, 0]}]}

# The analytic shapes, each exact under its transform: a sphere scaled into an ellipsoid,
# a sheared box, capped and open cylinders, a cone, a disk and a triangle.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 3, 8], look_at: [0, 0.8, 0], fov: 50}
render: {ambient: 1, background: [0.6, 0.7, 0.85], antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: {type: checker, a: 0.8, b: 0.5, scale: 1}, ambient: 0.15}
  red:   {color: [0.85, 0.2, 0.15], specular: 0.5, shininess: 60}
  green: {color: [0.2, 0.7, 0.3], specular: 0.5, shininess: 60}
  blue:  {color: [0.2, 0.35, 0.85], specular: 0.5, shininess: 60}
  gold:  {color: [0.9, 0.7, 0.2], specular: 0.7, shininess: 100, reflect: 0.3}
lights:
  - {type: point, position: [4, 8, 6], intensity: 1}
objects:
  - {type: plane, material: floor}
  - {type: sphere, material: red, transform: [{scale: [1.2, 0.6, 0.6]}, {rotate_z: 25}, {translate: [-2.8, 1.0, 0]}]}
  - {type: box, min: [-0.5, 0, -0.5], max: [0.5, 1, 0.5], material: blue,
     transform: [{matrix: [1, 0.4, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]}, {translate: [-1.0, 0, 0.5]}]}
  - {type: cylinder, radius: 0.45, height: 1.4, material: green, transform: [{translate: [0.4, 0, -0.6]}]}
  - {type: cylinder, radius: 0.4, height: 0.6, capped: false, material: gold, transform: [{rotate_x: 70}, {translate: [0.5, 0.45, 1.4]}]}
  - {type: cone, radius: 0.6, height: 1.5, material: gold, transform: [{translate: [1.8, 0, 0]}]}
  - {type: disk, radius: 0.6, material: red, transform: [{rotate_x: 75}, {translate: [3.2, 0.75, -0.5]}]}
  - {type: triangle, vertices: [[-0.8, 0, -2.5], [0.8, 0, -2.5], [0, 1.8, -2.8]], material: blue}

# Deep glass recursion: a thick glass slab and three glass balls behind it, one inside a
# larger glass shell, in front of a checkered wall; every glass surface splits a ray in
# two (reflect 0.1, transmit 0.9, no Fresnel weights), 64 levels deep. The POV-Ray twin
# is glass.pov.
version: 1
image: {width: 640, height: 480}
camera: {position: [0, 1.5, 7], look_at: [0, 1.2, 0], fov: 50}
render: {max_depth: 64, min_strength: 0.001, background: [0.3, 0.3, 0.35], ambient: 1}
materials:
  floor: {color: {type: checker, a: [0.9, 0.9, 0.85], b: [0.2, 0.25, 0.6]}, ambient: 0.1, diffuse: 0.9}
  wall: {color: {type: checker, a: [0.9, 0.3, 0.2], b: [0.95, 0.85, 0.3]}, ambient: 0.1, diffuse: 0.9}
  glass: {color: 1, ambient: 0, diffuse: 0, specular: 0.9, shininess: 300, reflect: 0.1, transmit: 0.9, opacity: 0.1, ior: 1.5}
  water: {color: 1, ambient: 0, diffuse: 0, specular: 0.9, shininess: 300, reflect: 0.1, transmit: 0.9, opacity: 0.1, ior: 1.33}
lights:
  - {type: point, position: [3, 6, 8], intensity: 1}
objects:
  - {type: plane, point: [0, 0, 0], normal: [0, 1, 0], material: floor}
  - {type: plane, point: [0, 0, -3], normal: [0, 0, 1], material: wall}
  - {type: box, min: [-2.2, 0, 1.2], max: [2.2, 2.6, 2.0], material: glass}
  - {type: sphere, center: [-1.4, 0.8, -0.5], radius: 0.8, material: glass}
  - {type: sphere, center: [0.4, 1.0, -1.2], radius: 1.0, material: glass}
  - {type: sphere, center: [0.4, 1.0, -1.2], radius: 0.6, material: water}
  - {type: sphere, center: [1.8, 0.6, 0.2], radius: 0.6, material: glass}

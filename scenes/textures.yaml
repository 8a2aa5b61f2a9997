# Textures: a 3D checker on the floor (object space), stripes on a box, and an image
# mapped by each shape's uv (sphere: longitude/latitude; mesh: its own uvs).
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 2.5, 6.5], look_at: [0, 0.8, 0], fov: 50}
render: {ambient: 1, background: [0.2, 0.22, 0.25], antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: {type: checker, a: [0.85, 0.85, 0.8], b: [0.25, 0.3, 0.35], scale: 0.75}, ambient: 0.15}
  stripes: {color: {type: stripes, a: [0.9, 0.2, 0.2], b: [0.95, 0.95, 0.95], scale: 0.2}, specular: 0.2}
  map: {color: {type: image, file: assets/grid.png}, specular: 0.3, shininess: 60}
lights:
  - {type: point, position: [-3, 6, 5], intensity: 1}
objects:
  - {type: plane, material: floor}
  - {type: sphere, center: [-1.6, 1, 0], radius: 1, material: map, transform: [{rotate_y: -60}]}
  - {type: box, min: [-0.6, 0, -0.6], max: [0.6, 1.2, 0.6], material: stripes, transform: [{rotate_y: 30}, {translate: [0.6, 0, -0.8]}]}
  - type: mesh
    material: map
    positions: [[1.5, 0, 0.6], [3, 0, 0.6], [3, 1.5, 0.2], [1.5, 1.5, 0.2]]
    uvs: [[0, 0], [1, 0], [1, 1], [0, 1]]
    indices: [[0, 1, 2, 3]]

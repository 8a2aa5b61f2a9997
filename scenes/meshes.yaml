# Triangle meshes: a binary PLY icosphere shaded smoothly from its vertex normals, the
# same mesh flat (smooth: false), and an OBJ whose MTL gives per-face colours.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 2.2, 6], look_at: [0, 0.7, 0], fov: 50}
render: {ambient: 1, background: [0.1, 0.1, 0.12], antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: [0.5, 0.5, 0.5], ambient: 0.1}
  shiny: {color: [0.3, 0.5, 0.9], specular: 0.6, shininess: 80}
lights:
  - {type: point, position: [2, 5, 4], intensity: 1}
  - {type: directional, direction: [1, -1, -0.5], intensity: 0.3}
objects:
  - {type: plane, material: floor}
  - {type: mesh, file: assets/icosphere.ply, material: shiny, transform: [{scale: 0.8}, {translate: [-1.8, 0.8, 0]}]}
  - {type: mesh, file: assets/icosphere.ply, smooth: false, material: shiny, transform: [{scale: 0.8}, {translate: [0, 0.8, -0.5]}]}
  - {type: mesh, file: assets/pyramid.obj, transform: [{rotate_y: 20}, {translate: [1.9, 0, 0]}]}

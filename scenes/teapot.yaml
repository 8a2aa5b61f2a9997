# The Utah teapot (Martin Newell, 1975): its 32 bicubic Bezier patches read from
# assets/teapot.bpt and ray traced directly, with no tessellation; uv from the patches
# drive a stripe-free image texture on the second pot.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 4.5, 9], look_at: [0, 1.3, 0], fov: 45}
render: {ambient: 1, background: [0.15, 0.17, 0.22], max_depth: 4, antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: {type: checker, a: 0.8, b: 0.35, scale: 1}, ambient: 0.15}
  porcelain: {color: [0.92, 0.9, 0.85], specular: 0.6, shininess: 120, reflect: 0.12}
  painted: {color: {type: image, file: assets/grid.png}, specular: 0.4, shininess: 60}
lights:
  - {type: point, position: [4, 8, 6], intensity: 1}
  - {type: directional, direction: [-1, -1, -0.5], intensity: 0.25}
objects:
  - {type: plane, material: floor}
  - {type: bezier_patches, file: assets/teapot.bpt, material: porcelain,
     transform: [{rotate_x: -90}, {scale: 0.6}, {rotate_y: 20}, {translate: [-2.1, 0, 0]}]}
  - {type: bezier_patches, file: assets/teapot.bpt, material: painted,
     transform: [{rotate_x: -90}, {scale: 0.6}, {rotate_y: 160}, {translate: [2.1, 0, 0]}]}

# Tori, intersected directly through the ray-torus quartic (no tessellation): a glass ring,
# a gold ring seen nearly edge-on (grazing rays), and a torus cut in half by CSG.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 2.4, 6], look_at: [0, 0.6, 0], fov: 45}
render: {max_depth: 8, ambient: 1, background: [0.55, 0.65, 0.8], antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: {type: checker, a: 0.85, b: 0.35, scale: 0.5}, ambient: 0.15}
  gold: {color: [0.9, 0.65, 0.2], specular: 0.8, shininess: 150, reflect: 0.35}
  glass: {color: 1, ambient: 0, diffuse: 0, specular: 0.9, shininess: 400, reflect: 1, transmit: 1, ior: 1.5, fresnel: true, opacity: 0.2}
  red: {color: [0.8, 0.15, 0.1], specular: 0.4}
lights:
  - {type: point, position: [3, 6, 5], intensity: 1}
objects:
  - {type: plane, material: floor}
  - {type: torus, major: 0.65, minor: 0.22, material: glass, transform: [{rotate_x: 70}, {translate: [-1.7, 0.9, 0]}]}
  - {type: torus, major: 0.7, minor: 0.12, material: gold, transform: [{rotate_x: 8}, {translate: [0, 0.75, -0.5]}]}
  - type: difference
    material: red
    transform: [{rotate_y: -30}, {translate: [1.6, 0.3, 0]}]
    children:
      - {type: torus, major: 0.7, minor: 0.3}
      - {type: box, min: [-1.1, -0.4, 0], max: [1.1, 0.4, 1.1]}

# Whitted's scene (scenes/whitted.yaml without Fresnel weights): a mirror sphere, a glass
# sphere and a red ball over a checkered floor, one point light. The POV-Ray twin is
# whitted.pov; bench/povray/README.md says how they correspond.
version: 1
image: {width: 640, height: 480}
camera: {position: [0, 1.6, 6], look_at: [0, 1, 0], fov: 50}
render: {max_depth: 64, min_strength: 0.001, background: [0.35, 0.55, 0.95], ambient: [1, 1, 1]}
materials:
  floor: {color: {type: checker, a: [0.95, 0.15, 0.1], b: [0.95, 0.9, 0.1]}, ambient: 0.1, diffuse: 0.9}
  mirror: {color: 0.1, ambient: 0.02, diffuse: 0.1, specular: 0.8, shininess: 200, reflect: 0.85}
  glass: {color: 1, ambient: 0, diffuse: 0, specular: 0.9, shininess: 300, reflect: 0.1, transmit: 0.9, opacity: 0.1, ior: 1.5}
  red: {color: [1, 0, 0], ambient: 0.1, diffuse: 0.9, specular: 0.5, shininess: 40}
lights:
  - {type: point, position: [4, 7, 5], intensity: 1}
objects:
  - {type: plane, point: [0, 0, 0], normal: [0, 1, 0], material: floor}
  - {type: sphere, center: [-0.9, 1.0, -1.2], radius: 1.0, material: mirror}
  - {type: sphere, center: [0.75, 1.05, 1.0], radius: 0.75, material: glass}
  - {type: sphere, center: [2.5, 0.5, 0], radius: 0.5, material: red}

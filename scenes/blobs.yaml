# Blobs (metaballs): fields summed and cut at a threshold, intersected exactly as piecewise
# quartics. A chain of elements melting together, a glass blob, and one carved by an
# element of negative strength.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 2.2, 6.5], look_at: [0, 0.8, 0], fov: 45}
render: {max_depth: 8, ambient: 1, background: [0.5, 0.6, 0.75], antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: {type: checker, a: 0.85, b: 0.4, scale: 0.5}, ambient: 0.15}
  teal: {color: [0.1, 0.6, 0.6], specular: 0.7, shininess: 120, reflect: 0.15}
  glass: {color: 1, ambient: 0, diffuse: 0, specular: 0.9, shininess: 400, reflect: 1, transmit: 1, ior: 1.45, fresnel: true, opacity: 0.2}
  clay: {color: [0.85, 0.45, 0.3], specular: 0.3}
lights:
  - {type: point, position: [3, 6, 5], intensity: 1}
objects:
  - {type: plane, material: floor}
  - type: blob
    material: teal
    threshold: 0.4
    transform: [{translate: [-1.9, 0.9, 0]}]
    elements:
      - {center: [0, -0.5, 0], radius: 0.7}
      - {center: [0.2, 0.1, 0.1], radius: 0.6}
      - {center: [-0.1, 0.6, -0.1], radius: 0.55}
      - {center: [0.15, 1.0, 0.1], radius: 0.45}
  - type: blob
    material: glass
    threshold: 0.5
    transform: [{translate: [0, 0.75, 0.3]}]
    elements:
      - {center: [-0.35, 0, 0], radius: 0.8, strength: 1}
      - {center: [0.35, 0, 0], radius: 0.8, strength: 1}
      - {center: [0, 0.45, 0], radius: 0.6, strength: 0.8}
  - type: blob
    material: clay
    threshold: 0.3
    transform: [{translate: [1.8, 0.8, 0]}]
    elements:
      - {center: [0, 0, 0], radius: 1.1, strength: 1}
      - {center: [0.3, 0.35, 0.75], radius: 0.6, strength: -1.5}

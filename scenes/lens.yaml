# Glass made with CSG: a biconvex lens (the intersection of two spheres) magnifying the
# floor, and a glass ball with a spherical cavity (a difference: two interfaces, the
# inner one facing into the bubble). Shadows pass through both.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 3.2, 5.5], look_at: [0, 0.6, 0], fov: 45}
render: {max_depth: 10, ambient: 1, background: [0.6, 0.7, 0.85], antialias: {threshold: 0.1, depth: 3}}
materials:
  floor: {color: {type: checker, a: [0.9, 0.9, 0.85], b: [0.2, 0.25, 0.4], scale: 0.25}, ambient: 0.2}
  glass: {color: 1, ambient: 0, diffuse: 0, specular: 0.9, shininess: 500, reflect: 1, transmit: 1, ior: 1.5, fresnel: true, opacity: 0.15}
lights:
  - {type: point, position: [2, 6, 3], intensity: 0.9}
objects:
  - {type: plane, material: floor}
  - type: intersection
    material: glass
    transform: [{scale: 0.7}, {rotate_x: -25}, {translate: [-1.3, 1.0, 0]}]  # axis toward the camera
    children:
      - {type: sphere, center: [0, 0, -1.7], radius: 2}
      - {type: sphere, center: [0, 0, 1.7], radius: 2}
  - type: difference
    material: glass
    transform: [{translate: [1.3, 0.8, 0]}]
    children:
      - {type: sphere, radius: 0.8}
      - {type: sphere, radius: 0.45}

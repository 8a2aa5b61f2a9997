# A glass of water on a wooden table under a studio environment (CC0, Greg Zaal): the
# glass a CSG solid (a cylinder hollowed by a smaller one), the water a cylinder a hair
# inside it; the path tracer's stack of media gives each interface its relative index.
version: 1
image: {width: 640, height: 480}
camera: {position: [0, 3.2, 7.5], look_at: [0, 1.1, 0], fov: 42}
render: {integrator: path, samples: 128, max_depth: 24}
lights:
  - {type: environment, file: assets/hdri/studio.exr, intensity: 1.5, rotate_y: 60}
materials:
  glass: {type: dielectric, ior: 1.5}
  water: {type: dielectric, ior: 1.33, absorption: [0.02, 0.01, 0.005]}
  wood: {type: plastic, ior: 1.5, roughness: 0.15, reflectance: {type: stripes, a: [0.45, 0.27, 0.12], b: [0.36, 0.2, 0.09], scale: 0.15}}
objects:
  - {type: box, min: [-4, -0.3, -3], max: [4, 0, 3], material: wood}
  - type: difference
    material: glass
    children:
      - {type: cylinder, radius: 1, height: 2.4, capped: true}
      - {type: cylinder, radius: 0.9, height: 2.5, capped: true, transform: [{translate: [0, 0.15, 0]}]}
  - {type: cylinder, radius: 0.895, height: 1.4, capped: true, material: water, transform: [{translate: [0, 0.155, 0]}]}
  - {type: sphere, center: [2.2, 0.6, 0.6], radius: 0.6, material: {type: principled, base_color: [0.9, 0.25, 0.1], roughness: 0.35}}

# The physically based materials side by side under one rectangular light and a dim sky:
# diffuse, smooth and rough plastic, smooth and rough glass, principled (glTF's
# metallic-roughness) dielectric and metal, and a mix of diffuse and gold.
version: 1
image: {width: 640, height: 320}
camera: {position: [0, 2.6, 10], look_at: [0, 0.6, 0], fov: 52}
render: {integrator: path, samples: 96, max_depth: 10}
lights:
  - {type: area, corner: [-2, 4, -1], u: [4, 0, 0], v: [0, 0, 2], intensity: 6}
  - {type: environment, color: [0.08, 0.1, 0.14]}
materials:
  gold: {type: conductor, metal: Au, roughness: 0.1}
  clay: {type: diffuse, reflectance: [0.6, 0.55, 0.5]}
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.6, b: 0.35, scale: 0.5}}}
  - {type: sphere, center: [-4.2, 0.55, 0], radius: 0.55, material: clay}
  - {type: sphere, center: [-3.0, 0.55, 0], radius: 0.55, material: {type: plastic, reflectance: [0.1, 0.3, 0.8], ior: 1.5}}
  - {type: sphere, center: [-1.8, 0.55, 0], radius: 0.55, material: {type: plastic, reflectance: [0.1, 0.3, 0.8], ior: 1.5, roughness: 0.25}}
  - {type: sphere, center: [-0.6, 0.55, 0], radius: 0.55, material: {type: dielectric, ior: 1.5}}
  - {type: sphere, center: [0.6, 0.55, 0], radius: 0.55, material: {type: dielectric, ior: 1.5, roughness: 0.2}}
  - {type: sphere, center: [1.8, 0.55, 0], radius: 0.55, material: {type: principled, base_color: [0.8, 0.1, 0.1], roughness: 0.3}}
  - {type: sphere, center: [3.0, 0.55, 0], radius: 0.55, material: {type: principled, base_color: [0.95, 0.64, 0.54], metallic: 1, roughness: 0.35}}
  - {type: sphere, center: [4.2, 0.55, 0], radius: 0.55, material: {type: mix, materials: [clay, gold], amount: {type: stripes, a: 1, b: 0, scale: 0.15}}}

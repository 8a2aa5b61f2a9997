# The named metals, measured (Au, Ag, Cu, Al, Cr; their eta and k reduced to RGB), as
# mirrors in the front row and Trowbridge-Reitz rough (alpha 0.2) behind, under a sunset.
version: 1
image: {width: 640, height: 360}
camera: {position: [0, 3.2, 10], look_at: [0, 0.4, 0], fov: 44}
render: {integrator: path, samples: 64, max_depth: 8}
lights:
  - {type: environment, file: assets/hdri/sunset.exr, rotate_y: 200}
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.55, b: 0.25, scale: 0.6}}}
  - {type: sphere, center: [-3.2, 0.6, 1], radius: 0.6, material: {type: conductor, metal: Au}}
  - {type: sphere, center: [-1.6, 0.6, 1], radius: 0.6, material: {type: conductor, metal: Ag}}
  - {type: sphere, center: [0, 0.6, 1], radius: 0.6, material: {type: conductor, metal: Cu}}
  - {type: sphere, center: [1.6, 0.6, 1], radius: 0.6, material: {type: conductor, metal: Al}}
  - {type: sphere, center: [3.2, 0.6, 1], radius: 0.6, material: {type: conductor, metal: Cr}}
  - {type: sphere, center: [-3.2, 0.6, -0.8], radius: 0.6, material: {type: conductor, metal: Au, roughness: 0.2}}
  - {type: sphere, center: [-1.6, 0.6, -0.8], radius: 0.6, material: {type: conductor, metal: Ag, roughness: 0.2}}
  - {type: sphere, center: [0, 0.6, -0.8], radius: 0.6, material: {type: conductor, metal: Cu, roughness: 0.2}}
  - {type: sphere, center: [1.6, 0.6, -0.8], radius: 0.6, material: {type: conductor, metal: Al, roughness: 0.2}}
  - {type: sphere, center: [3.2, 0.6, -0.8], radius: 0.6, material: {type: conductor, metal: Cr, roughness_u: 0.05, roughness_v: 0.4}}

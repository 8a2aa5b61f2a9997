# Every object, light and material type in a few pixels: a seed that reaches them all.
version: 1
image: {width: 8, height: 6}
camera: {position: [0, 1, 6], look_at: [0, 0, 0], fov: 50, aperture: 0.01, focus_distance: 6, shutter: [0, 1]}
render: {max_depth: 3, samples: 1, integrator: path, sampler: sobol, filter: gaussian}
lights:
  - {type: point, position: [2, 3, 4], intensity: 5}
  - {type: spot, position: [0, 4, 0], direction: [0, -1, 0], angle: 30}
  - {type: directional, direction: [-1, -1, -1]}
  - {type: area, corner: [-0.5, 3, -0.5], u: [1, 0, 0], v: [0, 0, 1], samples: 2}
materials:
  glass: {type: dielectric, ior: 1.5, roughness: 0.1}
  gold: {type: conductor, metal: Au, roughness: 0.2}
  plastic: {type: plastic, reflectance: '#3060c0', roughness: 0.3}
  mixed: {type: mix, materials: [glass, gold], amount: 0.5}
  checker: {color: {type: checker, a: 1, b: 0.2, scale: 4}}
definitions:
  ball: {type: sphere, radius: 0.3, material: gold}
objects:
  - {type: plane, material: checker}
  - {type: sphere, material: glass}
  - {type: box, min: [1, 0, 0], max: [1.5, 0.5, 0.5], material: plastic}
  - {type: cylinder, radius: 0.2, height: 0.5, transform: [{translate: [-1, 0, 0]}]}
  - {type: cone, radius: 0.2, height: 0.5, transform: [{translate: [-1.5, 0, 0]}]}
  - {type: disk, radius: 0.3, transform: [{translate: [0, 0.01, 1]}]}
  - {type: torus, major: 0.3, minor: 0.1, material: mixed}
  - {type: rectangle, corner: [-0.5, 2, 0.5], u: [1, 0, 0], v: [0, 0, -1], material: {emission: 4}}
  - {type: triangle, vertices: [[0, 0, 2], [0.5, 0, 2], [0, 0.5, 2]]}
  - {type: mesh, positions: [[0,0,0],[1,0,0],[0,1,0]], indices: [[0, 1, 2]], transform: [{translate: [2, 0, 0]}]}
  - {type: blob, threshold: 0.5, elements: [{center: [0, 0, 0], radius: 0.5, strength: 1}]}
  - {type: julia, c: [-0.2, 0.6, 0.2, 0], accuracy: 1e-3, transform: [{scale: 0.3}]}
  - {type: mandelbulb, power: 8, iterations: 4, accuracy: 1e-3, transform: [{scale: 0.3}, {translate: [1, 1, 0]}]}
  - {type: instance, of: ball, transform: [{translate: [0, 1, 0]}], bounds: obb}
  - {type: group, bounds: sphere, children: [{type: instance, of: ball}]}
  - {type: difference, children: [{type: box}, {type: sphere, radius: 1.2}]}
  - {type: sphere, radius: 0.2, transform: [{translate: [0, 0, 0]}], transform_end: [{translate: [0.2, 0, 0]}]}

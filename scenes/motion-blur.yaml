# Motion blur over the shutter [0, 1]: a ball rolling to the right (translation), a
# striped box turning a quarter about y (its rotation slerped), and a distributed ray
# tracer (Cook et al. 1984) rendering them with soft shadows from the area light.
version: 1
image: {width: 640, height: 360}
camera: {position: [0, 2, 7], look_at: [0, 0.8, 0], fov: 45, shutter: [0, 1]}
render: {integrator: distributed, samples: 64, max_depth: 6, ambient: 0.15}
lights:
  - {type: area, corner: [-1.5, 5, -1.5], u: [3, 0, 0], v: [0, 0, 3], intensity: 4}
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.8, b: 0.3, scale: 0.5}}}
  - {type: sphere, center: [0, 0.6, 1], radius: 0.6, material: {type: plastic, reflectance: [0.85, 0.2, 0.1], roughness: 0.05}, transform: [{translate: [-1.2, 0, 0]}], transform_end: [{translate: [0.3, 0, 0]}]}
  - type: box
    min: [-0.5, 0, -0.5]
    max: [0.5, 1.4, 0.5]
    material: {type: diffuse, reflectance: {type: stripes, a: 0.9, b: 0.1, scale: 0.25}}
    keyframes:
      - {time: 0, transform: [{translate: [2, 0, -1.5]}]}
      - {time: 1, transform: [{rotate_y: 90}, {translate: [2, 0, -1.5]}]}
  - {type: sphere, center: [-1.5, 0.9, -2], radius: 0.9, material: {type: conductor, metal: Al, roughness: 0.15}}

# Newton's experiment: a narrow beam of white light (a D65 spot light of half-angle 0.6
# degrees) through a 60-degree SF11 prism near minimum deviation, spread into its
# spectrum on a white wall 3 m beyond. The rainbow is a caustic of a delta light seen on
# a diffuse wall, which only light paths find: bidirectional path tracing, spectral.
#   snell render scenes/prism-wall.yaml -o prism-wall.png
version: 1
image: {width: 320, height: 200}
camera: {position: [-1.6, 2.2, 2.2], look_at: [1.3, -0.2, -0.5], fov: 50}
render: {integrator: bdpt, samples: 64, max_depth: 8, spectral: true}
lights:
  - {type: spot, position: [-4.43, 0, -2.31], direction: [0.836, 0, 0.548], angle: 0.6,
     inner_angle: 0.4, color: 1, intensity: 4000, spectrum: D65}
  - {type: environment, color: 0.06}
objects:
  - type: intersection
    material: {type: dielectric, ior: SF11}
    children:
      - {type: box, min: [-1, -0.5, -1], max: [1, 0.5, 1]}
      - {type: plane, point: [-0.5, 0, 0], normal: [-0.8660254, 0, 0.5]}
      - {type: plane, point: [0.5, 0, 0], normal: [0.8660254, 0, 0.5]}
      - {type: plane, point: [0, 0, 0], normal: [0, 0, -1]}
  - {type: plane, point: [0, -0.501, 0], normal: [0, 1, 0], material: {type: diffuse, reflectance: 0.25}}
  - {type: plane, point: [2.76, 0, -1.21], normal: [-0.836, 0, 0.548], material: {type: diffuse, reflectance: 0.8}}

# Participating media under the volpath integrator: a spot light's beam through a box of
# thin fog (god rays; the box is an interface, a boundary without a surface), a ball of
# milky, forward-scattering medium (an interface too: light reaches its inside directly),
# and a water ball of ink that only absorbs, on a checkered floor. (Milk inside glass
# would be lit only through the refracting surface, which next-event estimation cannot
# cross: under small lights that needs the bidirectional methods of a later step.)
version: 1
image: {width: 640, height: 360}
camera: {position: [0, 1.6, 6], look_at: [0, 0.9, 0], fov: 50}
render: {integrator: volpath, samples: 64, max_depth: 6}
media:
  fog: {sigma_a: 0.01, sigma_s: 0.12, g: 0.5}
  milky: {sigma_a: [0.02, 0.03, 0.06], sigma_s: [3.0, 3.3, 3.8], g: 0.7}
  ink: {sigma_a: [2.5, 1.2, 0.4]}
lights:
  - {type: spot, position: [-2.5, 3.8, 0.5], direction: [0.54, -0.8, -0.1], angle: 14, falloff: 4, intensity: 40}
  - {type: area, corner: [1, 3.9, 2], u: [2, 0, 0], v: [0, 0, 2], intensity: 6}
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.75, b: 0.25, scale: 0.5}}}
  - {type: box, min: [-3.5, 0.001, -3], max: [3.5, 4, 2.5], interior: fog}
  - {type: sphere, center: [-0.9, 0.7, 0], radius: 0.7, interior: milky}
  - {type: sphere, center: [0.9, 0.6, 0.3], radius: 0.6, material: {type: dielectric, ior: 1.33}, interior: ink}

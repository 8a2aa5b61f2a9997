# Dense scattering inside dielectrics under a cool sky and a large, soft key light: a
# glass of milk (the glass a CSG solid, the milk a cylinder of index 1.35 filled with a
# bright, nearly non-absorbing medium) and a wax candle (a rough dielectric of index
# 1.44 around a forward-scattering medium that absorbs blue most: light enters, wanders
# and leaves warm, as subsurface scattering looks). Light reaches the media only
# through the refracting surfaces, so volpath finds the lights by sampling the BSDFs
# and the phase functions: the lights are large, since a small bright one would be
# found by few paths and its light would come as sparkles (in any unidirectional path
# tracer). The coefficients are per scene unit (the glass is 2 units wide), chosen for
# the look.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 2.6, 7.2], look_at: [0, 1.05, 0], fov: 40}
render: {integrator: volpath, samples: 256, max_depth: 96}
lights:
  - {type: environment, color: [0.55, 0.6, 0.7]}
  - {type: area, corner: [-7, 1, 4], u: [0, 0, -4], v: [0, 5, 0], intensity: 2.5}
media:
  milk: {sigma_s: [6, 6.3, 6.6], sigma_a: [0.01, 0.02, 0.06], g: 0}
  wax: {sigma_s: [4.5, 4.3, 4.1], sigma_a: [0.05, 0.25, 0.9], g: 0.5}
materials:
  glass: {type: dielectric, ior: 1.5}
  wood: {type: plastic, ior: 1.5, roughness: 0.15, reflectance: {type: stripes, a: [0.45, 0.27, 0.12], b: [0.36, 0.2, 0.09], scale: 0.15}}
objects:
  - {type: box, min: [-5, -0.3, -3], max: [5, 0, 3], material: wood}
  - type: difference
    material: glass
    transform: [{translate: [-1.3, 0, 0]}]
    children:
      - {type: cylinder, radius: 1, height: 2.4, capped: true}
      - {type: cylinder, radius: 0.9, height: 2.5, capped: true, transform: [{translate: [0, 0.15, 0]}]}
  - {type: cylinder, radius: 0.895, height: 1.7, capped: true, material: {type: dielectric, ior: 1.35}, interior: milk, transform: [{translate: [-1.3, 0.155, 0]}]}
  - {type: cylinder, radius: 0.65, height: 1.9, capped: true, material: {type: dielectric, ior: 1.44, roughness: 0.35}, interior: wax, transform: [{translate: [1.4, 0, 0.3]}]}

# Veach's multiple importance sampling test (his thesis, fig. 9.2): four plates of
# increasing roughness (GGX alpha 0.005 to 0.1) under four spherical lights of equal
# power and radii 0.03 to 0.9. Render with render.strategy light or bsdf to see the
# two estimators MIS combines.
version: 1
image: {width: 640, height: 420}
camera: {position: [0, 2, 15], look_at: [0, -2, 2.5], fov: 38}
render: {integrator: path, max_depth: 0, samples: 64, strategy: mis, background: 0.02}
objects:
  - {type: rectangle, corner: [-4.0000, -3.4619, 4.4962], u: [8.0000, 0.0000, 0.0000], v: [0.0000, 0.1238, -0.9923], material: {type: conductor, eta: 0.2, k: 3.5, roughness: 0.005}}
  - {type: rectangle, corner: [-4.0000, -2.7992, 3.2901], u: [8.0000, 0.0000, 0.0000], v: [0.0000, 0.1984, -0.9801], material: {type: conductor, eta: 0.2, k: 3.5, roughness: 0.02}}
  - {type: rectangle, corner: [-4.0000, -2.2532, 2.0760], u: [8.0000, 0.0000, 0.0000], v: [0.0000, 0.3064, -0.9519], material: {type: conductor, eta: 0.2, k: 3.5, roughness: 0.05}}
  - {type: rectangle, corner: [-4.0000, -1.8579, 0.8283], u: [8.0000, 0.0000, 0.0000], v: [0.0000, 0.5159, -0.8567], material: {type: conductor, eta: 0.2, k: 3.5, roughness: 0.1}}
  - {type: sphere, center: [-3.75, 0, 0], radius: 0.03, material: {type: diffuse, reflectance: 0, emission: 555.5556}}
  - {type: sphere, center: [-1.25, 0, 0], radius: 0.1, material: {type: diffuse, reflectance: 0, emission: 50.0000}}
  - {type: sphere, center: [1.25, 0, 0], radius: 0.3, material: {type: diffuse, reflectance: 0, emission: 5.5556}}
  - {type: sphere, center: [3.75, 0, 0], radius: 0.9, material: {type: diffuse, reflectance: 0, emission: 0.6173}}

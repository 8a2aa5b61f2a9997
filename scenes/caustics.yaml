# Caustics (the chapter's "indirect specular effects", slide 70): a glass ball on a table
# focuses a small lamp's light into a bright spot, and a polished metal ring (a CSG
# cylinder minus a cylinder) throws its cardioid. Unidirectional path tracing finds this
# light only by chance (a path must hit the tiny lamp after the glass or the ring);
# bidirectional path tracing and photon mapping trace it from the lamp.
#   snell render scenes/caustics.yaml                      # bdpt, 64 samples
#   snell render scenes/caustics.yaml --integrator sppm    # photon mapping: smoother
#   snell render scenes/caustics.yaml --integrator path    # the same light, far noisier
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 3.2, 5.2], look_at: [0, 0.35, 0], fov: 46}
render: {integrator: bdpt, samples: 64, max_depth: 8}
materials:
  table: {type: diffuse, reflectance: 0.7}
  glass: {type: dielectric, ior: 1.5}
  gold: {type: conductor, metal: Au}
  lamp: {type: diffuse, reflectance: 0, emission: [300, 280, 250]}
objects:
  - type: mesh
    material: table
    positions: [[-6, 0, -6], [6, 0, -6], [6, 0, 6], [-6, 0, 6]]
    indices: [[0, 3, 2, 1]]
  - {type: sphere, center: [-0.9, 0.6, 0.2], radius: 0.6, material: glass}
  - type: difference
    material: gold
    children:
      - {type: cylinder, radius: 0.8, height: 0.45, transform: [{translate: [1.1, 0, -0.1]}]}
      - {type: cylinder, radius: 0.74, height: 0.65, transform: [{translate: [1.1, -0.1, -0.1]}]}
  - {type: sphere, center: [-2.6, 2.4, 0.6], radius: 0.06, material: lamp}

version: 1
image: {width: 8, height: 8}
camera: {position: [0, 1, 5], look_at: [0, 0, 0]}
render: {integrator: distributed, samples: 1, spectral: true, ambient: 0.2}
lights: [{type: environment, color: 1}]
materials:
  leaf: {type: diffuse_transmission, reflectance: 0.3, transmittance: [0.4, 0.5, 0.1],
         alpha: {type: checker, space: uv, uv_scale: [4, 4]}, alpha_cutoff: 0.5}
  coat: {type: principled, base_color: [0.8, 0.1, 0.1], metallic: 0.3, specular: 0.5,
         specular_color: [1, 0.5, 0.5], clearcoat: 1, clearcoat_roughness: 0.2}
  rough: {type: conductor, reflectance: [0.9, 0.6, 0.3], roughness: 0.2, distribution: beckmann}
  glass: {type: dielectric, roughness: 0.1, distribution: beckmann}
objects:
  - type: mesh
    positions: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    indices: [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    subdivide: 2
    corner_uvs: [[0, 0], [1, 0], [1, 1]]
    material: leaf
  - type: sphere
    material:
      type: diffuse
      reflectance:
        type: projected
        projection: spherical
        transform: [{rotate_x: 30}]
        texture: {type: checker, space: uv, uv_scale: [8, 4]}
  - {type: sphere, center: [2, 0, 0], material: coat}
  - {type: sphere, center: [-2, 0, 0], material: rough}
  - {type: box, material: glass}
  - type: mesh
    positions: [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1]]
    indices: [[0, 1, 2, 3]]
    material:
      type: diffuse
      reflectance:
        type: projected
        projection: planar
        v1: [1, 0, 0]
        v2: [0, 0, 1]
        offset: [0.5, 0]
        texture: {type: checker, space: uv}

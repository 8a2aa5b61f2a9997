# A swimming pool (the issue's caustics scene): sunlight through a rippled water surface
# (scenes/assets/pool-water.ply, a displaced mesh written by scripts/make-pool.py) is
# focused into the bright net of lines on the tiled floor. Seen from above the water,
# every such path is specular-diffuse-specular (camera, water, floor, water, lamp):
# neither path tracing nor bidirectional path tracing can join its diffuse vertex to
# both ends, so it is photon mapping's scene.
#   snell render scenes/pool.yaml                          # sppm, 64 iterations
#   snell render scenes/pool.yaml --integrator path        # the caustics are missing
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 3.6, 5.4], look_at: [0, -0.7, 0], fov: 42}
render: {integrator: sppm, samples: 64, photon_radius: 0.02, max_depth: 10}
# The sun: a spot light far above, its cone just covering the pool (photons then go
# where the caustics are), a point so that the caustics are sharp.
lights:
  - {type: spot, position: [4, 12, -6], direction: [-4, -13, 6], angle: 14, inner_angle: 12,
     color: [1, 0.95, 0.85], intensity: 900}
materials:
  tiles:
    type: diffuse
    reflectance: {type: checker, space: uv, uv_scale: [10, 10], a: [0.55, 0.75, 0.8],
                  b: [0.85, 0.9, 0.9]}
  stone: {type: diffuse, reflectance: [0.6, 0.57, 0.52]}
  water: {type: dielectric, ior: 1.33}
objects:
  # The pool: a floor at y = -1 and four walls up to the deck at y = 0.15.
  - type: mesh
    material: tiles
    positions: [[-2, -1, -2], [2, -1, -2], [2, -1, 2], [-2, -1, 2]]
    uvs: [[0, 0], [1, 0], [1, 1], [0, 1]]
    indices: [[0, 3, 2, 1]]
  - type: mesh
    material: tiles
    positions: [[-2, -1, -2], [2, -1, -2], [2, 0.15, -2], [-2, 0.15, -2],
                [2, -1, 2], [-2, -1, 2], [-2, 0.15, 2], [2, 0.15, 2]]
    uvs: [[0, 0], [1, 0], [1, 0.29], [0, 0.29], [0, 0], [1, 0], [1, 0.29], [0, 0.29]]
    indices: [[0, 1, 2, 3], [4, 5, 6, 7], [1, 4, 7, 2], [5, 0, 3, 6]]
  # The deck around it.
  - {type: box, min: [-4, -1.2, -4], max: [-2, 0.15, 4], material: stone}
  - {type: box, min: [2, -1.2, -4], max: [4, 0.15, 4], material: stone}
  - {type: box, min: [-2, -1.2, -4], max: [2, 0.15, -2], material: stone}
  - {type: box, min: [-2, -1.2, 2], max: [2, 0.15, 4], material: stone}
  # The water, its surface a little below the deck.
  - {type: mesh, file: assets/pool-water.ply, material: water}

# Chromatic aberration: a thick biconvex lens made with CSG (the intersection of two
# spheres) of Schott SF11, whose index falls from 1.83 in the violet to 1.77 in the red,
# magnifying a black-and-white chart. Each wavelength focuses at its own distance, so
# the chart's edges seen through the lens are fringed in colour, more toward the rim.
# In RGB (render.spectral: false) the lens has one index and the fringes vanish.
version: 1
image: {width: 400, height: 300}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 40}
render: {integrator: path, samples: 128, max_depth: 8, spectral: true}
lights:
  - {type: environment, color: 1}
objects:
  - type: intersection
    material: {type: dielectric, ior: SF11}
    transform: [{translate: [0, 0, 1.2]}]
    children:
      - {type: sphere, center: [0, 0, -1.1], radius: 1.5}
      - {type: sphere, center: [0, 0, 1.1], radius: 1.5}
  - type: plane
    point: [0, 0, -1.5]
    normal: [0, 0, 1]
    material: {type: diffuse, reflectance: {type: checker, a: 0.9, b: 0.02, scale: 0.25}}

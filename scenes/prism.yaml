# The chapter's prism (slides 15.11-15.12): a white slit of light seen through a
# 60-degree prism of Schott SF11 glass, near minimum deviation. A spectral render
# spreads the slit into its spectrum (violet bent most); in RGB the glass has one
# index (its n_d) and the slit stays white. Render both:
#   snell render scenes/prism.yaml -o prism.png
#   snell render scenes/prism.yaml -o prism-rgb.png   (with render.spectral: false)
version: 1
image: {width: 320, height: 240}
camera: {position: [3.59, 0, -1.76], look_at: [0.25, 0, 0.433], fov: 30}
render: {integrator: path, samples: 64, max_depth: 12, spectral: true}
lights:
  # A vertical slit 3 cm wide, 5 m from the prism's left face, facing it.
  - {type: area, corner: [-4.4176, -0.3, -2.3346], u: [0, 0.6, 0], v: [-0.01644, 0, 0.02508],
     color: 1, intensity: 60}  # RGB white: D65 in a spectral render
  - {type: environment, color: 0.03}
objects:
  # Three faces of an equilateral triangle (apex toward +z) between two caps.
  - type: intersection
    material: {type: dielectric, ior: SF11}
    children:
      - {type: box, min: [-1, -0.5, -1], max: [1, 0.5, 1]}
      - {type: plane, point: [-0.5, 0, 0], normal: [-0.8660254, 0, 0.5]}
      - {type: plane, point: [0.5, 0, 0], normal: [0.8660254, 0, 0.5]}
      - {type: plane, point: [0, 0, 0], normal: [0, 0, -1]}
  - {type: plane, point: [0, -0.501, 0], normal: [0, 1, 0], material: {type: diffuse, reflectance: 0.3}}

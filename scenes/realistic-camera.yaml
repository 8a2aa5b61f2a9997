# A real lens: the double-Gauss 50 mm f/2 of lenses/dgauss-50mm.dat, wide open (its
# 17.1 mm stop) on a 35 mm film, focused on the middle sphere 8 m away. Traced element
# by element, the lens blurs what lies before and behind the plane in focus (the blur's
# shape the stop's, cut by the other elements toward the corners: the "cat's eye" of
# real lenses) and darkens the corners (vignetting). The image is the irradiance on the
# film, a fifth of the radiance at f/2, so the sky is made brighter to match. Scene
# units are metres.
version: 1
image: {width: 640, height: 360}
camera: {position: [0, 1.0, 8], look_at: [0, 0.5, 0], projection: realistic, lens: lenses/dgauss-50mm.dat, aperture_diameter: 17.1, focus_distance: 8}
render: {integrator: path, samples: 128, max_depth: 6}
lights:
  - {type: environment, file: assets/hdri/studio.exr, intensity: 5.6}
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.7, b: 0.2, scale: 0.5}}}
  - {type: sphere, center: [-0.9, 0.3, 5], radius: 0.3, material: {type: plastic, reflectance: [0.8, 0.2, 0.1], roughness: 0.1}}
  - {type: sphere, center: [0, 0.5, 0], radius: 0.5, material: {type: plastic, reflectance: [0.2, 0.7, 0.2], roughness: 0.1}}
  - {type: sphere, center: [1.6, 0.6, -8], radius: 0.6, material: {type: plastic, reflectance: [0.1, 0.3, 0.9], roughness: 0.1}}

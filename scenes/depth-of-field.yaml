# A thin lens (camera.aperture 0.25, focused on the middle sphere at 6 units): the
# nearer and farther spheres blur by their distance from the plane in focus.
version: 1
image: {width: 640, height: 360}
camera: {position: [0, 1.2, 7], look_at: [0, 0.6, 0], fov: 40, aperture: 0.25, focus_distance: 6.93}
render: {integrator: path, samples: 128, max_depth: 6}
lights:
  - {type: environment, file: assets/hdri/studio.exr}
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.7, b: 0.2, scale: 0.5}}}
  - {type: sphere, center: [-1.8, 0.6, 3], radius: 0.6, material: {type: plastic, reflectance: [0.8, 0.2, 0.1], roughness: 0.1}}
  - {type: sphere, center: [0, 0.6, 0], radius: 0.6, material: {type: plastic, reflectance: [0.2, 0.7, 0.2], roughness: 0.1}}
  - {type: sphere, center: [1.8, 0.6, -4], radius: 0.6, material: {type: plastic, reflectance: [0.1, 0.3, 0.9], roughness: 0.1}}

# Near clipping (15.23): the camera sits inside a shell of spheres and `near` cuts away
# everything closer than 3.5, so the scene is seen through the shell.
# near_shape: plane clips along a plane at that distance instead of a sphere.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 1, 0], look_at: [0, 1, -5], fov: 70, near: 3.5, near_shape: sphere}
render: {ambient: 1, background: [0.1, 0.12, 0.2], antialias: {threshold: 0.1, depth: 3}}
lights:
  - {type: point, position: [0, 4, -2], intensity: 1}
materials:
  shell: {color: [0.9, 0.3, 0.2]}
  inner: {color: [0.3, 0.8, 0.4], specular: 0.5}
objects:
  - {type: plane, material: {color: {type: checker, a: 0.9, b: 0.3, scale: 1}}}
  - {type: sphere, center: [0, 1, 0], radius: 2.5, material: shell}
  - {type: sphere, center: [-1.2, 1, -5], radius: 0.8, material: inner}
  - {type: sphere, center: [1.2, 1, -5], radius: 0.8, material: inner}

# A plume of smoke: a grid medium (scenes/assets/smoke.raw, written by
# scripts/make-smoke.py) inside an interface box, lit by a warm key light and a cool sky,
# rendered by the volpath integrator (delta tracking for paths, ratio tracking for
# shadow rays).
version: 1
image: {width: 480, height: 480}
camera: {position: [0, 1.6, 4.6], look_at: [0, 1.3, 0], fov: 45}
render: {integrator: volpath, samples: 64, max_depth: 8}
media:
  smoke:
    type: grid
    sigma_s: 9
    sigma_a: 1.5
    g: 0.4
    min: [-1, 0, -1]
    max: [1, 3, 1]
    resolution: [32, 48, 32]
    file: assets/smoke.raw
lights:
  - {type: point, position: [3, 4, 3], color: [1, 0.85, 0.65], intensity: 90}
  - {type: environment, color: [0.12, 0.16, 0.24]}
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.6, b: 0.35, scale: 0.5}}}
  - {type: box, min: [-1, 0.001, -1], max: [1, 3, 1], interior: smoke}

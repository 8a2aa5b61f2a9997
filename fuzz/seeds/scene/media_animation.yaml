version: 1
image: {width: 8, height: 6}
camera:
  position: [0, 1, 4]
  look_at: [0, 0.5, 0]
  medium: haze
  keyframes:
    - {time: 0, position: [0, 1, 4]}
    - {time: 1, position: [1, 1.5, 4], fov: 40}
render: {integrator: volpath, samples: 2, max_depth: 3, frame_time: 0.5}
media:
  haze: {sigma_a: 0.01, sigma_s: 0.05, g: 0.3}
  puff: {type: grid, sigma_s: [1, 2, 3], sigma_a: 0.1, Le: [0.1, 0, 0], min: [-1, 0, -1], max: [1, 2, 1], resolution: [2, 2, 2], density: [0, 1, 2, 3, 3, 2, 1, 0]}
lights: [{type: point, position: [2, 3, 2], intensity: 5}]
objects:
  - {type: box, min: [-1, 0, -1], max: [1, 2, 1], interior: puff}
  - {type: sphere, center: [0, 0.5, 1.5], radius: 0.3, material: {type: dielectric, ior: 1.4}, interior: haze}
  - type: difference
    interior: puff
    children:
      - {type: sphere, radius: 0.4}
      - {type: sphere, center: [0.2, 0, 0], radius: 0.2}

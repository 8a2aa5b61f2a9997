# A quaternion Julia set alone, for the benchmark line in docs/performance.md.
version: 1
image: {width: 640, height: 480}
camera: {position: [0, 1.6, 5.2], look_at: [0, 0.9, 0], fov: 45}
render: {ambient: 1}
lights: [{type: point, position: [2, 5, 5]}]
objects:
  - {type: plane}
  - {type: julia, c: [-0.2, 0.6, 0.2, 0.0], transform: [{scale: 0.9}, {translate: [0, 1, 0]}]}

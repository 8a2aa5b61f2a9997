version: 1
include: [included.yaml]
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
render: {samples: 2}
objects: [{type: sphere, center: [2, 0, 0]}]

version: 1
include: [loop_b.yaml]
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}

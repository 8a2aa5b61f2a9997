version: 1
include: [loop_a.yaml]

# Finite numbers whose difference overflows (once an endless grid walk).
version: 1
camera: {position: [0, 0, 1e308], look_at: [0, 0, -1e308]}
render: {accelerator: grid}
objects: [{type: sphere}]

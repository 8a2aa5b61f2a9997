# A film far over the memory limit.
version: 1
image: {width: 65536, height: 4096}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
objects: [{type: sphere}]

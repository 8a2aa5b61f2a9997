version: 1
image: {width: 8, height: 6}
camera: {position: [0.5, 0.5, 3], look_at: [0.5, 0.5, 0], medium: sky}
render: {integrator: volpath, samples: 2}
media: {sky: {type: cloud,ÿÿÿÿ resolution: [6, 5, 4], density: 2, wispiness: 0.3, frequency: 4, sigma_s: 1, transform: [{scale: [2, 1, 1]}]}}
objects: [{type3}]

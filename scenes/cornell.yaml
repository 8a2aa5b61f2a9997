# The Cornell box from Cornell's published data (geometry in millimetres, measured
# spectra reduced to linear sRGB), written by scripts/make-cornell.py.
version: 1
image: {width: 512, height: 512}
camera: {position: [278, 273, -800], look_at: [278, 273, 0], fov: 39.3077}
render: {integrator: path, samples: 64, max_depth: 8}
materials:
  white: {type: diffuse, reflectance: [0.738, 0.7362, 0.7351]}
  red: {type: diffuse, reflectance: [0.4722, 0.0472, 0.0488]}
  green: {type: diffuse, reflectance: [0.0879, 0.3983, 0.0845]}
  light: {type: diffuse, reflectance: 0.78, emission: [17.199, 11.4715, 3.0445]}
objects:
  - type: mesh
    name: floor
    material: white
    smooth: false
    positions: [[552.8, 0, 0], [0, 0, 0], [0, 0, 559.2], [549.6, 0, 559.2]]
    indices: [[0, 1, 2, 3]]
  - type: mesh
    name: ceiling
    material: white
    smooth: false
    positions: [[556, 548.8, 0], [556, 548.8, 559.2], [0, 548.8, 559.2], [0, 548.8, 0], [343, 548.8, 227], [343, 548.8, 332], [213, 548.8, 332], [213, 548.8, 227]]
    indices: [[0, 1, 2, 3], [7, 6, 5, 4]]
  - type: mesh
    name: back
    material: white
    smooth: false
    positions: [[549.6, 0, 559.2], [0, 0, 559.2], [0, 548.8, 559.2], [556, 548.8, 559.2]]
    indices: [[0, 1, 2, 3]]
  - type: mesh
    name: greenwall
    material: green
    smooth: false
    positions: [[0, 0, 559.2], [0, 0, 0], [0, 548.8, 0], [0, 548.8, 559.2]]
    indices: [[0, 1, 2, 3]]
  - type: mesh
    name: redwall
    material: red
    smooth: false
    positions: [[552.8, 0, 0], [549.6, 0, 559.2], [556, 548.8, 559.2], [556, 548.8, 0]]
    indices: [[0, 1, 2, 3]]
  - type: mesh
    name: smallbox
    material: white
    smooth: false
    positions: [[130, 165, 65], [82, 165, 225], [240, 165, 272], [290, 165, 114], [290, 0, 114], [290, 165, 114], [240, 165, 272], [240, 0, 272], [130, 0, 65], [130, 165, 65], [290, 165, 114], [290, 0, 114], [82, 0, 225], [82, 165, 225], [130, 165, 65], [130, 0, 65], [240, 0, 272], [240, 165, 272], [82, 165, 225], [82, 0, 225], [290, 0, 114], [240, 0, 272], [82, 0, 225], [130, 0, 65]]
    indices: [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [8, 9, 10], [8, 10, 11], [12, 13, 14], [12, 14, 15], [16, 17, 18], [16, 18, 19], [20, 21, 22], [20, 22, 23]]
  - type: mesh
    name: largebox
    material: white
    smooth: false
    positions: [[423, 330, 247], [265, 330, 296], [314, 330, 456], [472, 330, 406], [423, 0, 247], [423, 330, 247], [472, 330, 406], [472, 0, 406], [472, 0, 406], [472, 330, 406], [314, 330, 456], [314, 0, 456], [314, 0, 456], [314, 330, 456], [265, 330, 296], [265, 0, 296], [265, 0, 296], [265, 330, 296], [423, 330, 247], [423, 0, 247], [472, 0, 406], [314, 0, 456], [265, 0, 296], [423, 0, 247]]
    indices: [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [8, 9, 10], [8, 10, 11], [12, 13, 14], [12, 14, 15], [16, 17, 18], [16, 18, 19], [20, 21, 22], [20, 22, 23]]
  - type: mesh
    name: luminaire
    material: light
    smooth: false
    positions: [[343, 548.3, 227], [343, 548.3, 332], [213, 548.3, 332], [213, 548.3, 227]]
    indices: [[0, 1, 2, 3]]

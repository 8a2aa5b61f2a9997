# Veach's bidirectional scene (Veach 1997, fig. 10.3, after Veach and Guibas 1995): a lamp
# inside a glass egg on a table lights a room. Every path from a surface to the lamp
# crosses the glass, so next-event estimation is blocked and path tracing finds the
# lamp only when a bounce happens to refract straight into it; bidirectional path
# tracing starts paths at the lamp, out through the glass, and connects them.
#   snell render scenes/lamp-in-egg.yaml                     # bdpt
#   snell render scenes/lamp-in-egg.yaml --integrator path   # for comparison
version: 1
image: {width: 480, height: 360}
camera: {position: [0, 1.6, 4.2], look_at: [0, 0.9, 0], fov: 50}
render: {integrator: bdpt, samples: 64, max_depth: 8}
materials:
  wall: {type: diffuse, reflectance: 0.7}
  floor: {type: diffuse, reflectance: {type: checker, a: 0.6, b: 0.3, scale: 0.5}}
  wood: {type: plastic, reflectance: [0.45, 0.25, 0.12], roughness: 0.3}
  glass: {type: dielectric, ior: 1.5}
  filament: {type: diffuse, reflectance: 0, emission: [400, 330, 240]}
objects:
  - {type: mesh, material: floor, positions: [[-3,0,-2],[3,0,-2],[3,0,5],[-3,0,5]], indices: [[0,3,2,1]]}
  - {type: mesh, material: wall, positions: [[-3,0,-2],[3,0,-2],[3,3,-2],[-3,3,-2]], indices: [[0,1,2,3]]}
  - {type: mesh, material: wall, positions: [[-3,0,-2],[-3,0,5],[-3,3,5],[-3,3,-2]], indices: [[0,3,2,1]]}
  - {type: mesh, material: wall, positions: [[-3,3,-2],[3,3,-2],[3,3,5],[-3,3,5]], indices: [[0,3,2,1]]}
  - {type: box, min: [-0.8, 0.55, -0.6], max: [0.8, 0.62, 0.4], material: wood}
  - {type: box, min: [-0.75, 0, -0.55], max: [-0.68, 0.55, -0.48], material: wood}
  - {type: box, min: [0.68, 0, -0.55], max: [0.75, 0.55, -0.48], material: wood}
  - {type: box, min: [-0.75, 0, 0.28], max: [-0.68, 0.55, 0.35], material: wood}
  - {type: box, min: [0.68, 0, 0.28], max: [0.75, 0.55, 0.35], material: wood}
  - {type: sphere, radius: 0.3, material: glass, transform: [{scale: [1, 1.35, 1]}, {translate: [0, 1.025, -0.1]}]}
  - {type: sphere, center: [0, 1.0, -0.1], radius: 0.04, material: filament}

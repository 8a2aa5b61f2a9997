# Scene graph: named materials inherited down nested groups, transforms composed from
# parent to child, and `definitions` placed many times with `instance`.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 4, 9], look_at: [0, 0.6, 0], fov: 45}
render: {ambient: 1, background: [0.75, 0.8, 0.9], antialias: {threshold: 0.1, depth: 3}}
materials:
  trunk: {color: [0.45, 0.3, 0.15]}
  leaves: {color: [0.2, 0.6, 0.25], specular: 0.2}
  snow: {color: [0.95, 0.95, 1.0]}
definitions:
  tree:
    type: group
    material: leaves
    children:
      - {type: cylinder, radius: 0.12, height: 0.6, material: trunk}
      - {type: cone, radius: 0.6, height: 1.0, transform: [{translate: [0, 0.5, 0]}]}
      - {type: cone, radius: 0.45, height: 0.8, transform: [{translate: [0, 1.0, 0]}]}
  snowy_tree:
    type: group
    children:
      - {type: instance, of: tree}
      - {type: sphere, radius: 0.12, material: snow, transform: [{translate: [0, 1.85, 0]}]}
lights:
  - {type: directional, direction: [-0.5, -1, -0.7], intensity: 0.9}
objects:
  - {type: plane, material: snow}
  - {type: instance, of: snowy_tree, transform: [{translate: [-2.5, 0, 0]}]}
  - {type: instance, of: tree, transform: [{scale: 1.5}, {translate: [0, 0, -1]}]}
  - {type: instance, of: snowy_tree, transform: [{scale: [1, 0.7, 1]}, {translate: [2.5, 0, 0.5]}]}
  - type: group
    transform: [{translate: [0, 0, 2]}]
    children:
      - {type: instance, of: tree, transform: [{scale: 0.6}, {translate: [-1, 0, 0]}]}
      - {type: instance, of: tree, transform: [{scale: 0.5}, {translate: [1, 0, 0.3]}]}

# A die: a cube rounded by intersecting it with a sphere, with its pips cut out by small
# spheres (CSG difference); the pips take the cut-out spheres' dark material.
version: 1
image: {width: 640, height: 400}
camera: {position: [2.6, 2.4, 3.4], look_at: [0, 0.5, 0], fov: 40}
render: {ambient: 1, background: [0.2, 0.22, 0.28], antialias: {threshold: 0.1, depth: 3}}
materials:
  ivory: {color: [0.95, 0.93, 0.88], specular: 0.4, shininess: 60, reflect: 0.05}
  pip: {color: [0.05, 0.05, 0.08], specular: 0.2}
  felt: {color: [0.1, 0.45, 0.2]}
lights:
  - {type: point, position: [3, 5, 4], intensity: 1}
  - {type: directional, direction: [-1, -1, 0.3], intensity: 0.25}
objects:
  - {type: plane, material: felt}
  - type: difference
    material: ivory
    transform: [{rotate_y: 20}, {translate: [0, 0.5, 0]}]
    children:
      - type: intersection
        children:
          - {type: box, min: [-0.5, -0.5, -0.5], max: [0.5, 0.5, 0.5]}
          - {type: sphere, radius: 0.68}
      - type: group
        material: pip
        children:
          # one on top (+y)
          - {type: sphere, center: [0, 0.55, 0], radius: 0.09}
          # two on the front (+z)
          - {type: sphere, center: [-0.22, 0.22, 0.55], radius: 0.09}
          - {type: sphere, center: [0.22, -0.22, 0.55], radius: 0.09}
          # three on the right (+x)
          - {type: sphere, center: [0.55, 0.25, -0.25], radius: 0.09}
          - {type: sphere, center: [0.55, 0, 0], radius: 0.09}
          - {type: sphere, center: [0.55, -0.25, 0.25], radius: 0.09}

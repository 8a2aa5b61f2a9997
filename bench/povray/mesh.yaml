# A triangle mesh (mesh.obj, written by make_mesh.py: a torus knot, or the Stanford
# bunny in bench/povray.sh) on a checkered floor beside a mirror, two point lights.
# The POV-Ray twin is mesh.pov.
version: 1
image: {width: 640, height: 480}
camera: {position: [0, 2.2, 5.5], look_at: [0, 0.9, 0], fov: 50}
render: {max_depth: 64, min_strength: 0.001, background: [0.4, 0.5, 0.7], ambient: 1}
materials:
  floor: {color: {type: checker, a: 0.8, b: 0.3}, ambient: 0.1, diffuse: 0.9}
  mirror: {color: 0.2, ambient: 0, diffuse: 0.2, reflect: 0.6}
  clay: {color: [0.9, 0.75, 0.5], ambient: 0.1, diffuse: 0.8, specular: 0.5, shininess: 60}
lights:
  - {type: point, position: [3, 6, 5], intensity: 0.8}
  - {type: point, position: [-5, 4, 2], intensity: 0.3}
objects:
  - {type: plane, point: [0, 0, 0], normal: [0, 1, 0], material: floor}
  - {type: box, min: [-3, 0, -2.2], max: [3, 3, -2], material: mirror}
  - {type: mesh, file: mesh.obj, material: clay}

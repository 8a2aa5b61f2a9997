# The classic scene of Turner Whitted's 1980 paper "An improved illumination model for
# shaded display": a mirror sphere and a glass sphere above a checkered floor, one point
# light. This is the built-in demo: `snell render` with no scene renders it.
version: 1
image: {width: 640, height: 480}
camera:
  position: [0, 1.6, 6]
  look_at: [0, 1, 0]
  fov: 50
render:
  antialias: {threshold: 0.1, depth: 3}
  max_depth: 6
  background: [0.35, 0.55, 0.95]
  ambient: [1, 1, 1]
materials:
  floor:
    color: {type: checker, a: [0.95, 0.15, 0.1], b: [0.95, 0.9, 0.1], scale: 1}
    ambient: 0.1
    diffuse: 0.9
  mirror:
    color: [0.1, 0.1, 0.1]
    diffuse: 0.1
    ambient: 0.02
    specular: 0.8
    shininess: 200
    reflect: 0.85
  glass:
    color: [1, 1, 1]
    ambient: 0
    diffuse: 0.02
    specular: 0.9
    shininess: 300
    reflect: 1
    transmit: 1
    ior: 1.5
    fresnel: true
    opacity: 0.1
lights:
  - {type: point, position: [4, 7, 5], intensity: 1}
objects:
  - {type: plane, point: [0, 0, 0], normal: [0, 1, 0], material: floor}
  - {type: sphere, center: [-0.9, 1.0, -1.2], radius: 1.0, material: mirror}
  - {type: sphere, center: [0.75, 1.05, 1.0], radius: 0.75, material: glass}

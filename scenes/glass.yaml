# Refraction done right: a glass sphere half sunk in a water box (touching and nested
# dielectrics: the index on each side of every interface comes from the media the ray is
# in), a tinted absorbing glass slab (Beer-Lambert), and a Fresnel-weighted clear sphere.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 2.2, 7], look_at: [0, 0.7, 0], fov: 50}
render: {max_depth: 10, ambient: 1, background: [0.55, 0.7, 0.9], antialias: {threshold: 0.1, depth: 3}}
materials:
  tiles: {color: {type: checker, a: [0.9, 0.9, 0.9], b: [0.15, 0.2, 0.3], scale: 0.5}, ambient: 0.15}
  water: {color: 1, ambient: 0, diffuse: 0, specular: 0.6, shininess: 200, reflect: 1, transmit: 1, ior: 1.33, fresnel: true, absorption: [0.25, 0.08, 0.04]}
  glass: {color: 1, ambient: 0, diffuse: 0, specular: 0.9, shininess: 400, reflect: 1, transmit: 1, ior: 1.5, fresnel: true}
  amber: {color: [1, 0.7, 0.3], ambient: 0, diffuse: 0, specular: 0.8, shininess: 300, reflect: 1, transmit: 1, ior: 1.55, fresnel: true, absorption: [0.1, 0.6, 2.0]}
lights:
  - {type: point, position: [3, 6, 4], intensity: 0.9}
objects:
  - {type: plane, material: tiles}
  - {type: box, min: [-3.2, 0, -1.2], max: [-0.6, 0.8, 1.2], material: water}
  - {type: sphere, center: [-1.9, 0.8, 0], radius: 0.6, material: glass}
  - {type: box, min: [-0.3, 0, -0.8], max: [0.5, 1.6, 0.8], material: amber, transform: [{rotate_y: 25}]}
  - {type: sphere, center: [2.0, 0.9, 0.2], radius: 0.9, material: glass}

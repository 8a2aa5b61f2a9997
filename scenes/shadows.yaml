# Shadow rays filtered by transparent occluders (slide 35): each surface a shadow ray
# crosses keeps (1 - opacity) * colour of the light; below render.shadow_cutoff the light
# is blocked. Left to right: opacity 1, 0.5 (tinted), 0.99 (below the cutoff: as opaque).
# Lit by a spot light and a soft area light.
version: 1
image: {width: 640, height: 400}
camera: {position: [0, 5, 7], look_at: [0, 0.4, 0], fov: 55}
render: {ambient: 1, background: [0.05, 0.05, 0.08], antialias: {threshold: 0.1, depth: 3}}
materials:
  ground: {color: [0.8, 0.8, 0.8], ambient: 0.05}
  opaque: {color: [0.2, 0.4, 0.9], specular: 0.3, shininess: 40}
  half:   {color: [1.0, 0.6, 0.2], transmit: 0.5, opacity: 0.5, diffuse: 0.3, specular: 0.3}
  faint:  {color: [0.3, 0.9, 0.3], transmit: 0.2, opacity: 0.99, diffuse: 0.4}
lights:
  - {type: spot, position: [0, 6, 1.5], direction: [0, -1, -0.25], angle: 40, falloff: 2, intensity: 0.8}
  - {type: area, corner: [-3.5, 4.5, 3], u: [1.5, 0, 0], v: [0, 0, 1.5], samples: 36, intensity: 0.5}
objects:
  - {type: plane, material: ground}
  - {type: box, min: [-0.5, 0.8, -0.5], max: [0.5, 1.0, 0.5], material: opaque, transform: [{translate: [-2.2, 0, 0]}]}
  - {type: box, min: [-0.5, 0.8, -0.5], max: [0.5, 1.0, 0.5], material: half}
  - {type: box, min: [-0.5, 0.8, -0.5], max: [0.5, 1.0, 0.5], material: faint, transform: [{translate: [2.2, 0, 0]}]}

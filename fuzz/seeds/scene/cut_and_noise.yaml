version: 1
image: {width: 8, height: 6, crop: [0.25, 0.75, 0, 0.5]}
camera: {position: [0, 2, 6], look_at: [0, 0.5, 0]}
render: {integrator: path, samples: 1}
materials:
  holes: {type: diffuse, alpha: {type: checker, space: uv, a: 1, b: 0, uv_scale: [12, 6]}}
  water: {type: dielectric, ior: 1.33, bump: {type: noise, noise: windy, transform: [{scale: 0.5}]}}
objects:
  - {type: sphere, radius: 0.8, y_min: -0.3, y_max: 0.6, phi_max: 270, material: holes}
  - {type: disk, radius: 0.7, inner_radius: 0.3, phi_max: 200, material: water}
  - {type: cylinder, radius: 0.5, height: 1.2, phi_max: 250, material: {type: diffuse, reflectance: {type: noise, noise: wrinkled, octaves: 3, roughness: 0.7}}}

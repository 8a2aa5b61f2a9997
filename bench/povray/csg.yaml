# The chapter's CSG tree (slides 59-67; scenes/csg.yaml): a box minus a sphere, joined
# with a cross of cylinders, the whole intersected with a larger sphere. Each surface
# keeps its own child's material. The POV-Ray twin is csg.pov.
version: 1
image: {width: 640, height: 480}
camera: {position: [3.2, 3.0, 5.2], look_at: [0, 0.9, 0], fov: 45}
render: {max_depth: 64, min_strength: 0.001, background: [0.55, 0.65, 0.8], ambient: 1}
materials:
  floor: {color: {type: checker, a: 0.85, b: 0.45}, ambient: 0.15, diffuse: 0.9}
  red:   {color: [0.85, 0.2, 0.15], ambient: 0.1, diffuse: 0.9, specular: 0.5, shininess: 80}
  blue:  {color: [0.2, 0.35, 0.9], ambient: 0.1, diffuse: 0.9, specular: 0.5, shininess: 80}
  gold:  {color: [0.9, 0.7, 0.2], ambient: 0.1, diffuse: 0.9, specular: 0.6, shininess: 120}
  green: {color: [0.25, 0.7, 0.3], ambient: 0.1, diffuse: 0.9, specular: 0.4, shininess: 60}
lights:
  - {type: point, position: [5, 8, 6], intensity: 1}
objects:
  - {type: plane, point: [0, 0, 0], normal: [0, 1, 0], material: floor}
  - type: intersection
    transform: [{rotate_y: 15}, {translate: [0, 1, 0]}]
    children:
      - type: union
        children:
          - type: difference
            children:
              - {type: box, min: [-0.8, -0.8, -0.8], max: [0.8, 0.8, 0.8], material: red}
              - {type: sphere, radius: 1.0, material: gold}
          - {type: cylinder, radius: 0.3, height: 2.4, material: blue, transform: [{translate: [0, -1.2, 0]}]}
          - {type: cylinder, radius: 0.3, height: 2.4, material: blue, transform: [{translate: [0, -1.2, 0]}, {rotate_x: 90}]}
          - {type: cylinder, radius: 0.3, height: 2.4, material: blue, transform: [{translate: [0, -1.2, 0]}, {rotate_z: 90}]}
      - {type: sphere, radius: 1.15, material: green}

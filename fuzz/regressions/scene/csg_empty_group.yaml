# A CSG child that builds no solid (once a null reference).
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 3, 5]}]
definitions: {nothing: {type: group, children: []}}
objects: [{type: difference, children: [{type: sphere}, {type: instance, of: nothing}]}]

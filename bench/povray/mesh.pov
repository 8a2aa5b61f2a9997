// A triangle mesh (mesh.inc, written by make_mesh.py: a torus knot, or the Stanford
// bunny in bench/povray.sh) on a checkered floor beside a mirror, two point lights.
// The snell twin is mesh.yaml.
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level 64 adc_bailout 0.001 }
#include "mesh.inc"
camera { perspective location <0, 2.2, 5.5> look_at <0, 0.9, 0> right -x*4/3 up y angle 50 }
background { rgb <0.4, 0.5, 0.7> }
light_source { <3, 6, 5> rgb 0.8 }
light_source { <-5, 4, 2> rgb 0.3 }
plane { y, 0 pigment { checker rgb 0.8 rgb 0.3 } finish { ambient 0.1 diffuse 0.9 } }
box { <-3, 0, -2.2>, <3, 3, -2> pigment { rgb 0.2 } finish { ambient 0 diffuse 0.2 reflection 0.6 } }
object { Mesh pigment { rgb <0.9, 0.75, 0.5> } finish { ambient 0.1 diffuse 0.8 phong 0.5 phong_size 60 } }

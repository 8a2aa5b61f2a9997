// The chapter's CSG tree (slides 59-67; snell's scenes/csg.yaml): a box minus a sphere,
// joined with a cross of cylinders, the whole intersected with a larger sphere. Each
// surface keeps its own child's finish. The snell twin is csg.yaml.
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level 64 adc_bailout 0.001 }
camera { perspective location <3.2, 3.0, 5.2> look_at <0, 0.9, 0> right -x*4/3 up y angle 45 }
background { rgb <0.55, 0.65, 0.8> }
light_source { <5, 8, 6> rgb 1 }
#declare F = finish { ambient 0.1 diffuse 0.9 };
plane { y, 0 pigment { checker rgb 0.85 rgb 0.45 } finish { ambient 0.15 diffuse 0.9 } }
intersection {
  union {
    difference {
      box { <-0.8, -0.8, -0.8>, <0.8, 0.8, 0.8>
        pigment { rgb <0.85, 0.2, 0.15> } finish { F phong 0.5 phong_size 80 } }
      sphere { 0, 1.0 pigment { rgb <0.9, 0.7, 0.2> } finish { F phong 0.6 phong_size 120 } }
    }
    #declare Blue = texture { pigment { rgb <0.2, 0.35, 0.9> } finish { F phong 0.5 phong_size 80 } };
    cylinder { <0, -1.2, 0>, <0, 1.2, 0>, 0.3 texture { Blue } }
    cylinder { <0, 0, -1.2>, <0, 0, 1.2>, 0.3 texture { Blue } }
    cylinder { <-1.2, 0, 0>, <1.2, 0, 0>, 0.3 texture { Blue } }
  }
  sphere { 0, 1.15 pigment { rgb <0.25, 0.7, 0.3> } finish { F phong 0.4 phong_size 60 } }
  rotate 15 * y
  translate <0, 1, 0>
}

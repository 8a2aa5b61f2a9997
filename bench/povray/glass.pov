// Deep glass recursion: a thick glass slab and three glass balls behind it, one inside a
// larger glass shell, in front of a checkered wall; every glass surface splits a ray in
// two (reflection 0.1, transmission 0.9, no Fresnel weights), 64 levels deep. The snell
// twin is glass.yaml.
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level 64 adc_bailout 0.001 }
camera { perspective location <0, 1.5, 7> look_at <0, 1.2, 0> right -x*4/3 up y angle 50 }
background { rgb <0.3, 0.3, 0.35> }
light_source { <3, 6, 8> rgb 1 }
plane { y, 0 pigment { checker rgb <0.9, 0.9, 0.85> rgb <0.2, 0.25, 0.6> } finish { ambient 0.1 diffuse 0.9 } }
plane { z, -3 pigment { checker rgb <0.9, 0.3, 0.2> rgb <0.95, 0.85, 0.3> } finish { ambient 0.1 diffuse 0.9 } }
#declare Glass = material {
  texture { pigment { rgbf <1, 1, 1, 0.9> }
    finish { ambient 0 diffuse 0 phong 0.9 phong_size 300 reflection 0.1 } }
  interior { ior 1.5 } };
box { <-2.2, 0, 1.2>, <2.2, 2.6, 2.0> material { Glass } }
sphere { <-1.4, 0.8, -0.5>, 0.8 material { Glass } }
sphere { <0.4, 1.0, -1.2>, 1.0 material { Glass } }
sphere { <0.4, 1.0, -1.2>, 0.6 material { Glass } interior { ior 1.33 } }
sphere { <1.8, 0.6, 0.2>, 0.6 material { Glass } }

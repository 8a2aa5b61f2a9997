// Whitted's scene (snell's scenes/whitted.yaml without Fresnel weights): a mirror
// sphere, a glass sphere and a red ball over a checkered floor, one point light.
// The snell twin is whitted.yaml; bench/povray/README.md says how they correspond.
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level 64 adc_bailout 0.001 }
camera { perspective location <0, 1.6, 6> look_at <0, 1, 0> right -x*4/3 up y angle 50 }
background { rgb <0.35, 0.55, 0.95> }
light_source { <4, 7, 5> rgb 1 }
plane { y, 0
  pigment { checker rgb <0.95, 0.15, 0.1> rgb <0.95, 0.9, 0.1> }
  finish { ambient 0.1 diffuse 0.9 } }
sphere { <-0.9, 1.0, -1.2>, 1.0
  pigment { rgb 0.1 }
  finish { ambient 0.02 diffuse 0.1 phong 0.8 phong_size 200 reflection 0.85 } }
sphere { <0.75, 1.05, 1.0>, 0.75
  pigment { rgbf <1, 1, 1, 0.9> }
  finish { ambient 0 diffuse 0 phong 0.9 phong_size 300 reflection 0.1 }
  interior { ior 1.5 } }
sphere { <2.5, 0.5, 0>, 0.5
  pigment { rgb <1, 0, 0> }
  finish { ambient 0.1 diffuse 0.9 phong 0.5 phong_size 40 } }

// A grid of 10 x 10 x 10 spheres in four finishes (three Phong colours and a mirror)
// over a grey floor, two point lights. The snell twin is spheres.yaml (written by
// make_spheres.py with the same formula for each sphere).
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level 64 adc_bailout 0.001 }
camera { perspective location <7, 8, 11> look_at <0, 2.6, 0> right -x*4/3 up y angle 45 }
background { rgb <0.2, 0.25, 0.35> }
light_source { <10, 15, 8> rgb 0.7 }
light_source { <-12, 10, 4> rgb 0.4 }
plane { y, 0 pigment { rgb 0.6 } finish { ambient 0.1 diffuse 0.8 } }
#declare Colors = array[3] { <0.85, 0.2, 0.15>, <0.2, 0.7, 0.3>, <0.2, 0.35, 0.9> };
#for (I, 0, 9)
  #for (J, 0, 9)
    #for (K, 0, 9)
      #declare C = <-2.7 + 0.6 * I, 0.4 + 0.6 * J, -2.7 + 0.6 * K>;
      #declare M = mod(I + J + K, 4);
      #if (M = 3)
        sphere { C, 0.24 pigment { rgb 0.2 }
          finish { ambient 0 diffuse 0.2 phong 0.9 phong_size 150 reflection 0.7 } }
      #else
        sphere { C, 0.24 pigment { rgb Colors[M] }
          finish { ambient 0.1 diffuse 0.8 phong 0.4 phong_size 60 } }
      #end
    #end
  #end
#end

<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="1e300"/><integer name="rr_depth" value="-1e300"/></integrator>
  <sensor type="perspective">
    <film type="hdrfilm">
      <integer name="width" value="1e200"/>
      <integer name="height" value="30"/>
      <integer name="crop_offset_x" value="1e20"/>
      <integer name="crop_width" value="-1e20"/>
    </film>
    <sampler type="independent"><integer name="sample_count" value="1e99"/></sampler>
  </sensor>
  <shape type="sphere"/>
</scene>

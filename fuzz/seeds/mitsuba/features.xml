<scene version="3.0.0">
  <!-- Every element and property kind the Mitsuba front end reads, small. -->
  <default name="spp" value="2"/>
  <integrator type="volpath"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/><string name="fov_axis" value="y"/>
    <transform name="to_world"><lookat origin="0, 1, -4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="multijitter"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/>
      <rfilter type="tent"/></film>
  </sensor>
  <texture type="checkerboard" id="c"><rgb name="color0" value="1"/><rgb name="color1" value="0"/></texture>
  <bsdf type="diffuse" id="d"><ref name="reflectance" id="c"/></bsdf>
  <bsdf type="roughdielectric" id="glass"><float name="alpha" value="0.1"/>
    <string name="int_ior" value="bk7"/></bsdf>
  <bsdf type="blendbsdf" id="b"><float name="weight" value="0.3"/><ref id="d"/>
    <bsdf type="conductor"><string name="material" value="Cu"/></bsdf></bsdf>
  <bsdf type="principled" id="p"><rgb name="base_color" value="0.8, 0.2, 0.1"/>
    <float name="metallic" value="0.5"/></bsdf>
  <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="0.5"/>
    <spectrum name="albedo" value="400:0.9, 700:0.5"/></medium>
  <emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="0,3,0" target="0,0,0" up="1,0,0"/></transform>
    <rgb name="intensity" value="5"/></emitter>
  <shape type="sphere"><ref id="glass"/><ref name="interior" id="fog"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/>
    <translate y="-1"/></transform><ref id="b"/></shape>
  <shape type="disk"><transform name="to_world"><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>
  <shape type="cylinder"><float name="radius" value="0.1"/><ref id="p"/></shape>
  <shape type="shapegroup" id="g"><shape type="cube"><ref id="d"/></shape></shape>
  <shape type="instance"><ref id="g"/><transform name="to_world"><matrix value="0.2 0 0 2 0 0.2 0 0 0 0 0.2 0 0 0 0 1"/></transform></shape>
</scene>

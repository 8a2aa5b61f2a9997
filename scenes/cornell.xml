<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box of scenes/cornell.yaml as a Mitsuba 3 scene: the same geometry
     (assets/cornell/*.obj), materials and light, for `snell render scenes/cornell.xml`
     and for Mitsuba itself. -->
<scene version="3.0.0">
  <default name="spp" value="64"/>
  <integrator type="path">
    <integer name="max_depth" value="10"/>
    <integer name="rr_depth" value="3"/>
  </integrator>
  <sensor type="perspective">
    <float name="fov" value="39.3077"/>
    <transform name="to_world">
      <lookat origin="278, 273, -800" target="278, 273, 0" up="0, 1, 0"/>
    </transform>
    <sampler type="ldsampler"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm">
      <integer name="width" value="512"/>
      <integer name="height" value="512"/>
      <rfilter type="box"/>
    </film>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.738, 0.7362, 0.7351"/></bsdf>
  <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.4722, 0.0472, 0.0488"/></bsdf>
  <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.0879, 0.3983, 0.0845"/></bsdf>
  <bsdf type="diffuse" id="light"><rgb name="reflectance" value="0.78, 0.78, 0.78"/></bsdf>
  <shape type="obj">
    <string name="filename" value="assets/cornell/floor.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="white"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="assets/cornell/ceiling.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="white"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="assets/cornell/back.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="white"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="assets/cornell/greenwall.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="green"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="assets/cornell/redwall.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="red"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="assets/cornell/smallbox.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="white"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="assets/cornell/largebox.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="white"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="assets/cornell/luminaire.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="light"/>
    <emitter type="area"><rgb name="radiance" value="17.199, 11.4715, 3.0445"/></emitter>
  </shape>
</scene>

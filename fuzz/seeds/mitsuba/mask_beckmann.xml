<scene version="3.0.0">
  <bsdf type="roughconductor" id="metal"><float name="alpha" value="0.2"/></bsdf>
  <bsdf type="mask" id="leaf"><float name="opacity" value="0.3"/><bsdf type="diffuse"/></bsdf>
  <bsdf type="roughdielectric" id="frost"><string name="distribution" value="beckmann"/></bsdf>
  <shape type="rectangle"><ref id="leaf"/></shape>
  <shape type="sphere"><ref id="metal"/></shape>
  <shape type="cube"><ref id="frost"/></shape>
</scene>

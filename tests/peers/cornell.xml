<?xml version="1.0" encoding="utf-8"?>
<!-- tests/peers/cornell.json in Mitsuba 3 (the same right-handed frame). A quad of the engine
     is Mitsuba's rectangle ([-1, 1]^2 in xy, facing +z) scaled to half its size; a box is the
     cube ([-1, 1]^3) scaled likewise; node transforms apply scale, rotation, translation in
     that order in both. The engine's max_depth counts bounces (1 = direct light), Mitsuba's
     counts path vertices including the camera's (2 = direct light): hence 6 for 5. Both pixel
     filters are the box of the pixel itself. The walls are two-sided, as the engine shades
     either side of a surface. -->
<scene version="3.0.0">
  <default name="spp" value="4096"/>
  <default name="width" value="32"/>
  <default name="height" value="32"/>
  <integrator type="path">
    <integer name="max_depth" value="6"/>
  </integrator>
  <sensor type="perspective">
    <string name="fov_axis" value="x"/>
    <float name="fov" value="39.3"/>
    <transform name="to_world">
      <lookat origin="0, 1, 3.9" target="0, 1, 0" up="0, 1, 0"/>
    </transform>
    <sampler type="independent">
      <integer name="sample_count" value="$spp"/>
    </sampler>
    <film type="hdrfilm">
      <integer name="width" value="$width"/>
      <integer name="height" value="$height"/>
      <string name="pixel_format" value="rgb"/>
      <rfilter type="box"/>
    </film>
  </sensor>

  <bsdf type="twosided" id="white"><bsdf type="diffuse"><rgb name="reflectance" value="0.73, 0.73, 0.73"/></bsdf></bsdf>
  <bsdf type="twosided" id="red"><bsdf type="diffuse"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf></bsdf>
  <bsdf type="twosided" id="green"><bsdf type="diffuse"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf></bsdf>

  <shape type="rectangle">  <!-- floor -->
    <transform name="to_world"><rotate x="1" angle="-90"/></transform>
    <ref id="white"/>
  </shape>
  <shape type="rectangle">  <!-- ceiling -->
    <transform name="to_world"><rotate x="1" angle="90"/><translate x="0" y="2" z="0"/></transform>
    <ref id="white"/>
  </shape>
  <shape type="rectangle">  <!-- back -->
    <transform name="to_world"><translate x="0" y="1" z="-1"/></transform>
    <ref id="white"/>
  </shape>
  <shape type="rectangle">  <!-- left -->
    <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1" z="0"/></transform>
    <ref id="red"/>
  </shape>
  <shape type="rectangle">  <!-- right -->
    <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1" z="0"/></transform>
    <ref id="green"/>
  </shape>
  <shape type="cube">  <!-- tall -->
    <transform name="to_world"><scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="18"/><translate x="-0.33" y="0.6" z="-0.3"/></transform>
    <ref id="white"/>
  </shape>
  <shape type="cube">  <!-- short -->
    <transform name="to_world"><scale x="0.3" y="0.3" z="0.3"/><rotate y="1" angle="-17"/><translate x="0.35" y="0.3" z="0.35"/></transform>
    <ref id="white"/>
  </shape>
  <shape type="rectangle">  <!-- the light: centre (0, 1.999, 0), 0.5 x 0.4, emitting downwards -->
    <transform name="to_world"><scale x="0.25" y="0.2" z="1"/><rotate x="1" angle="90"/><translate x="0" y="1.999" z="0"/></transform>
    <emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter>
  </shape>
</scene>

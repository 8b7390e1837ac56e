// tests/peers/heightfield.json in POV-Ray (x negated; see passes.inc).
#version 3.7;
#include "passes.inc"
global_settings { assumed_gamma 1.0 }

#declare Eye = <-11, 9, 14>;
camera {
  perspective
  location Eye
  look_at <-0.5, 1.2, 0>
  right x * image_width / image_height
  up y
  angle 60
}

#if (Pass = 2)
  light_source { <-0.6, 0.7, 0.4> * 1000 color rgb 1 parallel point_at <0, 0, 0> }  // the engine's directional light, mirrored
#end

// POV-Ray's height_field spans the unit square, image column i at x = i / (width - 1) and
// image row j at z = 1 - j / (height - 1) (the top row at z = 1), with heights of 16-bit
// values v / 65536. The engine puts column i at x = -extent/2 + i * extent / (size - 1), row j
// at z = -extent/2 + j * extent / (size - 1), and heights v / 65535 * base.scale. So: centre
// it, mirror x (the handedness) and z (the rows), and scale the heights by 65536 / 65535. Both
// split every cell along the same diagonal (measured: the distances agree within rounding,
// also on the map's terrace cliffs, where the other diagonal would move them by decimetres).
union {
  height_field {
    png "heightfield-map.png"
    translate <-0.5, 0, -0.5>
    scale <-16, 4 * 65536 / 65535, -16>
  }
  PeerPass(Eye)
}

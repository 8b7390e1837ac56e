// tests/peers/csg.json in POV-Ray (x negated; see passes.inc).
#version 3.7;
#include "passes.inc"
global_settings { assumed_gamma 1.0 }

#declare Eye = <-2.6, 2.9, 4.4>;
camera {
  perspective
  location Eye
  look_at <-0.1, 0.4, -0.1>
  right x * image_width / image_height
  up y
  angle 50
}

#if (Pass = 2)
  light_source { <-3, 6, 4> color rgb 1 }  // the engine's point light
#end

union {
  difference {  // "block": bitten_block
    box { <-0.8, -0.6, -0.6>, <0.8, 0.6, 0.6> }
    sphere { <-0.8, 0.6, 0.6>, 0.7 }
    cylinder { <0, -1, 0>, <0, 1, 0>, 0.3 rotate <90, 0, 0> translate <0.3, 0, 0> }
    rotate <0, -25, 0>
    translate <0.6, 0.6, 0>
  }
  union {  // "cone": ringed_cone
    cone { <0, -0.45, 0>, 0.4, <0, 0.45, 0>, 0 }
    torus { 0.45, 0.12 translate <0, -0.3, 0> }
    rotate <15, 0, -10>
    translate <-0.7, 0.55, -1.3>
  }
  sphere { <-1.3, 0.5, 0.7>, 0.5 }  // "ball"
  polygon { 5, <-2.5, 0, -2>, <2.5, 0, -2>, <2.5, 0, 2>, <-2.5, 0, 2>, <-2.5, 0, -2> }  // "floor"
  PeerPass(Eye)
}

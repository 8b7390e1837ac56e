// The data passes of the peer references (tests/peers/make-references). Each scene puts all
// of its objects, untextured and already placed, in one union textured PeerPass(camera
// location): a texture given after the objects' transforms stays in world space, as the
// distance function must. Passes 0 and 1 have no light sources and emit their pigment, so
// every pixel is the pigment itself:
//   Pass = 0: the silhouette mask, white objects on the black background;
//   Pass = 1: the distance from the camera to the first hit, divided by DistanceRange, as a
//             grey level (16-bit PNG: DistanceRange / 65535 metres per level);
//   Pass = 2: a grey diffuse picture under the scene's light, with hard shadows (the
//             benchmark bench/peers/run times it; not a reference, so not matched in
//             brightness: POV-Ray's lights do not fall off with distance by default).
// Pass and DistanceRange come from the command line (Declare=Pass=0 Declare=DistanceRange=64).
// The scenes are the engine's tests/peers/*.json mirrored into POV-Ray's left-handed frame:
// every x is negated, so rotations about y and z change sign and rotations about x do not.

#macro PeerPass(Eye)
  #local EyeX = Eye.x;
  #local EyeY = Eye.y;
  #local EyeZ = Eye.z;
  #if (Pass = 0)
    texture { pigment { rgb 1 } finish { emission 1 ambient 0 diffuse 0 specular 0 } }
  #elseif (Pass = 2)
    texture { pigment { rgb 0.6 } finish { ambient 0 diffuse 1 specular 0 } }
  #else
    texture {
      pigment {
        function { sqrt(pow(x - EyeX, 2) + pow(y - EyeY, 2) + pow(z - EyeZ, 2)) / DistanceRange }
        color_map { [0 rgb 0] [1 rgb 1] }
      }
      finish { emission 1 ambient 0 diffuse 0 specular 0 }
    }
  #end
#end

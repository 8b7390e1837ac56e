#pragma once

#include <solid/brep.h>

namespace solid {

// `brep` itself if it has a surface beneath (or no faces), else `scratch` made a triangulated
// copy of it: the analyses read the triangles of B-reps built face by face too.
const Brep& triangulated(const Brep& brep, Brep& scratch);

}  // namespace solid

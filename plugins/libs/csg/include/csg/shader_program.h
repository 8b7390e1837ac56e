#pragma once

// A CSG solid for a ray-casting rasterizer (engine::ShaderShape): the solid's evaluation program
// packed as floats, and GLSL that runs it per fragment with the same interval booleans, culling
// boxes and primitive spans as Solid::spans (in single precision). docs/csg.md, "In the viewer".

#include <csg/solid.h>

#include <cstddef>
#include <string>
#include <vector>

namespace csg {

// What the GLSL can hold: the span arena and the stack of span lists it runs the program in.
inline constexpr std::size_t kShaderMaxSpans = 256;
inline constexpr std::size_t kShaderMaxLists = 64;

// The program and the leaves in the layout csgShaderSource() reads; empty if the solid needs
// more spans or a deeper stack than the GLSL holds (the viewer then draws its tessellation).
std::vector<float> packForShader(const Solid& solid);

// GLSL 3.30 defining shapeIntersect() over `uniform samplerBuffer shapeData` (the packed floats)
// and honouring `uniform int shapeMaterialSlot` (engine/raster.h, ShaderShape).
const std::string& csgShaderSource();

}  // namespace csg

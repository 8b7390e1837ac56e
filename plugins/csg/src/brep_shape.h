#pragma once

// The shape the csg plugin renders for "representation": "brep" (docs/csg.md, "Rendering the
// B-rep"). Built from brep_shape.cpp when the B-rep libraries are there, otherwise from
// brep_shape_unavailable.cpp (plugins/csg/CMakeLists.txt).

#include <csg/parse.h>

#include <engine/geometry.h>
#include <engine/properties.h>

#include <memory>

namespace csg {

// The solid's B-rep as a triangle mesh with the tree's materials. Throws a SceneError at the
// "representation" key if the B-rep cannot be built, or if this build has no B-rep support.
std::shared_ptr<engine::Shape> brepShape(ParsedSolid parsed, const Representation& representation,
                                         const engine::Properties& properties);

}  // namespace csg

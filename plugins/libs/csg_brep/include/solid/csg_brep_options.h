#pragma once

// The B-rep options of a "csg" geometry's representation keys (brep_method, brep_resolution,
// brep_tolerance, brep_adaptivity), for the csg plugin and csg-info.

#include <solid/csg_brep.h>

#include <csg/parse.h>

namespace solid {

inline CsgBrepOptions csgBrepOptions(const csg::Representation& representation) {
    CsgBrepOptions options;
    options.method = representation.method == "exact"       ? BrepMethod::Exact
                     : representation.method == "level_set" ? BrepMethod::LevelSet
                                                            : BrepMethod::Auto;
    options.resolution = representation.resolution.value_or(options.resolution);
    // A tolerance, when given, sets the level set's voxel size instead of the resolution.
    options.tolerance = representation.tolerance.value_or(options.tolerance);
    options.adaptivity = representation.adaptivity.value_or(options.adaptivity);
    return options;
}

}  // namespace solid

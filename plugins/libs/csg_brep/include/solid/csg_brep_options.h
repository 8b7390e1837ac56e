#pragma once

// The B-rep options of a "csg" geometry's representation keys, for the plugin and csg-info.

#include <csg/parse.h>

#include <solid/csg_brep.h>

namespace csg {

inline solid::CsgBrepOptions brepOptions(const Representation& representation) {
    solid::CsgBrepOptions options;
    options.method = representation.method == "exact"       ? solid::BrepMethod::Exact
                     : representation.method == "level_set" ? solid::BrepMethod::LevelSet
                                                            : solid::BrepMethod::Auto;
    options.resolution = representation.resolution.value_or(options.resolution);
    // A tolerance, when given, sets the level set's voxel size instead of the resolution.
    options.tolerance = representation.tolerance.value_or(options.tolerance);
    options.adaptivity = representation.adaptivity.value_or(options.adaptivity);
    return options;
}

}  // namespace csg

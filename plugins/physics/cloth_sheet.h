#pragma once

// The cloth at rest, the part of a ClothSimulation that depends on where the cloth comes from:
// the settings' grid (structural, shear and bend springs by grid hops) or any triangle mesh
// (structural springs on its edges, bend springs across the edges two triangles share).

#include "cloth.h"

#include <cstdint>
#include <vector>

namespace physics {

struct ClothSheet {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;  // three per triangle
    std::vector<float> masses;           // kg
    std::vector<bool> pinned;
    // The structural springs, then the shear springs, then the bend springs.
    std::vector<Spring> springs;
    std::size_t structuralCount = 0, shearCount = 0;
    float area = 0.0f;  // m^2, at rest
    // Flat at rest (the grid): the straight line between two vertices lies in the sheet, so
    // their distance is the shortest way along it.
    bool flat = false;
};

// Both throw InvalidSetting naming the key of a setting they cannot build a sheet from, before
// allocating anything in proportion to it.
ClothSheet gridSheet(const ClothSettings& settings);
ClothSheet meshSheet(const ClothSettings& settings);

}  // namespace physics

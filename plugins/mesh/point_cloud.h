#pragma once

// Point clouds (a PLY or OBJ file with vertices only), drawn as spheres of one radius
// (spheres::SphereSetShape): their default radius and the material slots of their colours.

#include "imported_mesh.h"

#include <engine/math.h>

#include <cstdint>
#include <vector>

namespace meshio {

// The radius used when the scene gives none: half a percent of the cloud's bounding-box
// diagonal (1 for a cloud of one point).
float defaultPointRadius(const std::vector<glm::vec3>& positions);

// Material slots for the points' colours: equal colours share a slot. Up to kMaxColorSlots
// distinct colours are kept exactly; beyond, each channel is rounded to 8 levels (512
// colours). `palette` receives the colour of each slot.
inline constexpr std::size_t kMaxColorSlots = 1024;
std::vector<std::uint32_t> colorSlots(const std::vector<glm::vec3>& colors, std::vector<glm::vec3>& palette);

}  // namespace meshio

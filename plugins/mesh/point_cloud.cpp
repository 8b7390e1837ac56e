#include "point_cloud.h"

#include <cmath>
#include <map>
#include <tuple>

namespace meshio {

float defaultPointRadius(const std::vector<glm::vec3>& positions) {
    engine::Bounds3 bounds;
    for (const glm::vec3& p : positions) bounds.extend(p);
    const float diagonal = glm::length(bounds.upper - bounds.lower);
    return diagonal > 0.0f ? 0.005f * diagonal : 1.0f;
}

std::vector<std::uint32_t> colorSlots(const std::vector<glm::vec3>& colors, std::vector<glm::vec3>& palette) {
    using Key = std::tuple<float, float, float>;
    auto assign = [&](auto&& keyOf) {
        std::map<Key, std::uint32_t> slotOf;
        std::vector<std::uint32_t> slots;
        slots.reserve(colors.size());
        palette.clear();
        for (const glm::vec3& color : colors) {
            const glm::vec3 kept = keyOf(color);
            const auto [it, inserted] =
                slotOf.try_emplace(Key{kept.r, kept.g, kept.b}, static_cast<std::uint32_t>(palette.size()));
            if (inserted) palette.push_back(kept);
            slots.push_back(it->second);
        }
        return slots;
    };
    std::vector<std::uint32_t> slots = assign([](glm::vec3 c) { return c; });
    if (palette.size() <= kMaxColorSlots) return slots;
    constexpr float kLevels = 7.0f;  // 8 levels: 0, 1/7, ..., 1
    return assign([](glm::vec3 c) { return glm::round(glm::clamp(c, 0.0f, 1.0f) * kLevels) / kLevels; });
}

}  // namespace meshio

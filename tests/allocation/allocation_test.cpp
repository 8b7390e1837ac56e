// Per-frame evaluation allocates nothing: the viewer and the renderer evaluate every animated
// node's tracks each frame.

#include "counting_allocator.h"

#include <engine/animation.h>
#include <engine/registry.h>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

using engine::Interpolation;
using engine::test::AllocationCounter;

namespace {

engine::TransformAnimation animation(Interpolation mode) {
    engine::TransformAnimation a;
    for (int i = 0; i < 16; ++i) {
        const double time = 0.5 * i;
        const float x = static_cast<float>(i);
        a.translation.keys.push_back({time, glm::vec3(x, 2.0f * x, 0.0f)});
        a.rotation.keys.push_back({time, glm::angleAxis(0.3f * x, glm::vec3(0.0f, 1.0f, 0.0f))});
        a.scale.keys.push_back({time, glm::vec3(1.0f + 0.1f * x)});
    }
    a.translation.interpolation = a.rotation.interpolation = a.scale.interpolation = mode;
    return a;
}

}  // namespace

// Without this the other test would pass for a counter that sees nothing.
TEST(Allocation, CounterSeesAllocationsInsideTheEngineLibrary) {
    engine::Registry registry;
    engine::TypeInfo info{engine::Category::Geometry, "counted", "", "<test>", {}};

    std::size_t count = 0;
    {
        const AllocationCounter counter;
        registry.add(std::move(info));  // a node of the registry's map, allocated in the engine
        count = counter.count();
    }
    EXPECT_GT(count, 0u);
}

TEST(Allocation, EvaluatingKeyframeTracksAllocatesNothing) {
    for (Interpolation mode : {Interpolation::Step, Interpolation::Linear, Interpolation::Smooth}) {
        const engine::TransformAnimation tracks = animation(mode);
        const engine::Transform rest;

        std::size_t count = 0;
        {
            const AllocationCounter counter;
            for (int frame = -10; frame < 100; ++frame) tracks.evaluate(rest, frame / 12.0);  // before, on, between, after keys
            count = counter.count();
        }
        EXPECT_EQ(count, 0u) << "interpolation mode " << static_cast<int>(mode);
    }
}

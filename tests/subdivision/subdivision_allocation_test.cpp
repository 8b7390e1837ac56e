// Subdivider::evaluate(), the per-frame step of a subdivided deforming geometry, allocates
// nothing (tests/allocation's counting operator new, in a binary of its own).

#include "counting_allocator.h"

#include <subdivision/subdivision.h>

#include <gtest/gtest.h>

namespace {

TEST(SubdivisionAllocation, EvaluateAllocatesNothing) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    // A grid of 4 x 4 quads with per-face uvs, so that seam copies are written too.
    subdivision::Cage cage;
    for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) cage.positions.emplace_back(float(i), float(j), 0.0f);
    for (std::uint32_t j = 0; j < 4; ++j)
        for (std::uint32_t i = 0; i < 4; ++i) {
            const std::uint32_t a = j * 5 + i;
            cage.faceSizes.push_back(4);
            cage.faceVertices.insert(cage.faceVertices.end(), {a, a + 1, a + 6, a + 5});
            for (const glm::vec2 uv : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(1, 1), glm::vec2(0, 1)}) {
                cage.faceUvs.push_back(std::uint32_t(cage.uvs.size()));
                cage.uvs.push_back(uv);
            }
        }
    const subdivision::Subdivider subdivider(cage, 3);
    engine::TriangleMesh mesh = subdivider.mesh();
    ASSERT_GT(mesh.positions.size(), subdivider.refinedVertexCount());
    std::vector<glm::vec3> moved = cage.positions;
    std::size_t count = 0;
    {
        const engine::test::AllocationCounter counter;
        for (int frame = 0; frame < 10; ++frame) {
            for (glm::vec3& p : moved) p.z = 0.1f * float(frame) * p.x;
            subdivider.evaluate(moved, mesh);
        }
        count = counter.count();
    }
    EXPECT_EQ(count, 0u);
    // The counter sees allocations (otherwise the check above proves nothing).
    {
        const engine::test::AllocationCounter counter;
        const engine::TriangleMesh copy = subdivider.mesh();
        EXPECT_GT(counter.count(), 0u);
        EXPECT_EQ(copy.positions.size(), mesh.positions.size());
    }
}

}  // namespace

// Particles born on a mesh's surface and inside a CSG solid: on a mesh of two triangles of
// unequal area, births land on each in proportion to its area, uniformly within it, and leave
// along its normal; in a box with a ball cut out, every birth is inside by the solid's own test
// and the share in a slab is the slab's share of the volume (closed form).

#include "invalid_setting.h"
#include "particles.h"
#include "stepping.h"

#include <csg/solid.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using physics::ParticleSettings;
using physics::ParticleSimulation;
using physics::ParticleState;

// Particles that stay where they are born: no speed, no gravity, long lives.
ParticleSettings still(ParticleSettings::Emitter emitter) {
    ParticleSettings s;
    s.emitter = emitter;
    s.rate = 60000.0f;  // 1000 a step
    s.maxParticles = 1000000;
    s.speed = 0.0f;
    s.gravity = glm::vec3(0.0f);
    s.lifetime = 100.0f;
    return s;
}

TEST(MeshEmitter, BirthsAreUniformByAreaOverTrianglesOfUnequalSizeAndLeaveAlongTheNormal) {
    // Triangle 0: area 1/2 in the plane z = 0 facing +z. Triangle 1: area 3/2 in the plane
    // x = 2 facing +x. Three quarters of the births belong on the second.
    engine::TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {2, 0, -1}, {2, 3, 0}};
    mesh.indices = {0, 1, 2, 3, 4, 5};
    ParticleSettings s = still(ParticleSettings::Emitter::Mesh);
    s.surface = std::make_shared<physics::SurfaceSampler>(mesh);
    EXPECT_DOUBLE_EQ(s.surface->area(), 2.0);
    const auto born = physics_test::simulate<ParticleState>(ParticleSimulation(s), 20);
    ASSERT_EQ(born->positions.size(), 20000u);
    int onSecond = 0, inCentre = 0;
    glm::dvec3 centroidOfFirst(0.0);
    for (const glm::vec3& p : born->positions) {
        if (p.x > 1.5f) {
            EXPECT_NEAR(p.x, 2.0f, 1e-6f);
            ++onSecond;
            continue;
        }
        EXPECT_NEAR(p.z, 0.0f, 1e-6f);
        EXPECT_GE(std::min(p.x, p.y), -1e-6f);
        EXPECT_LE(p.x + p.y, 1.0f + 1e-6f);
        centroidOfFirst += glm::dvec3(p);
        // The triangle of the edges' midpoints: a quarter of the area.
        inCentre += p.x <= 0.5f && p.y <= 0.5f && p.x + p.y >= 0.5f;
    }
    const int onFirst = 20000 - onSecond;
    // Binomial standard errors are about 0.003 (shares) and 0.004 m (the mean): 5 of them.
    EXPECT_NEAR(onSecond / 20000.0, 0.75, 0.015);
    EXPECT_NEAR(double(inCentre) / onFirst, 0.25, 0.03);
    centroidOfFirst /= double(onFirst);
    EXPECT_NEAR(centroidOfFirst.x, 1.0 / 3.0, 0.02);
    EXPECT_NEAR(centroidOfFirst.y, 1.0 / 3.0, 0.02);

    // With speed and no spread, each particle leaves along its triangle's normal.
    s.speed = 2.0f;
    s.spread = 0.0f;
    s.rate = 600.0f;
    const auto moving = physics_test::simulate<ParticleState>(ParticleSimulation(s), 1);
    for (std::size_t i = 0; i < moving->positions.size(); ++i) {
        const glm::vec3 normal = moving->positions[i].x > 1.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
        EXPECT_NEAR(glm::distance(moving->velocities[i], 2.0f * normal), 0.0f, 1e-5f);
    }
}

TEST(MeshEmitter, AMeshWithoutAreaIsRefused) {
    engine::TriangleMesh flat;
    flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    flat.indices = {0, 1, 2};
    EXPECT_THROW(physics::SurfaceSampler{flat}, physics::InvalidSetting);
}

TEST(SolidEmitter, BirthsAreInsideTheSolidAndUniformByVolume) {
    // A 2 m box with a ball of 0.8 m cut out of its middle.
    auto solid = std::make_shared<csg::Solid>();
    const std::uint32_t box = solid->addLeaf(csg::Primitive::box({2.0, 2.0, 2.0}), csg::Affine{});
    const std::uint32_t ball = solid->addLeaf(csg::Primitive::sphere(0.8), csg::Affine{});
    solid->finalize(solid->addOperation(csg::Operation::Difference, box, ball));
    ParticleSettings s = still(ParticleSettings::Emitter::Solid);
    s.volume = std::make_shared<physics::VolumeSampler>(solid);
    const auto born = physics_test::simulate<ParticleState>(ParticleSimulation(s), 20);
    // The box holds the solid at 73%: 64 tries always find it.
    ASSERT_EQ(born->positions.size(), 20000u);
    int inSlab = 0;
    for (const glm::vec3& p : born->positions) {
        EXPECT_TRUE(solid->contains(glm::dvec3(p)));
        EXPECT_GT(glm::length(p), 0.8f - 1e-5f);
        inSlab += p.x > 0.5f;
    }
    // The slab x > 0.5 holds 1 x 2 x 2 m^3 less the ball's cap of height 0.3 m,
    // pi h^2 (3 r - h) / 3, out of 8 m^3 less the ball.
    const double pi = 3.14159265358979, h = 0.3, r = 0.8;
    const double slab = 2.0 - pi * h * h * (3.0 * r - h) / 3.0, volume = 8.0 - 4.0 / 3.0 * pi * r * r * r;
    EXPECT_NEAR(inSlab / 20000.0, slab / volume, 0.015);  // 0.308; the standard error is 0.0033
}

TEST(SolidEmitter, EmissionIsTheSameBitsOnOneAndTwoThreads) {
    auto solid = std::make_shared<csg::Solid>();
    solid->finalize(solid->addLeaf(csg::Primitive::torus(1.0, 0.3), csg::Affine{}));
    ParticleSettings s = still(ParticleSettings::Emitter::Solid);
    s.volume = std::make_shared<physics::VolumeSampler>(solid);
    s.speed = 1.0f;
    s.spread = 90.0f;
    const ParticleSimulation particles(s);
    const auto one = physics_test::simulate<ParticleState>(particles, 6, 1);
    const auto two = physics_test::simulate<ParticleState>(particles, 6, 2);
    engine::StateWriter a, b;
    one->write(a);
    two->write(b);
    EXPECT_EQ(a.bytes(), b.bytes());
    // A torus fills 44% of its box: all 64 tries miss with probability 0.56^64, never here.
    EXPECT_EQ(one->positions.size(), 6000u);
}

}  // namespace

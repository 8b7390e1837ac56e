// A test-only deforming geometry: a square grid whose vertices move with time by a closed-form
// formula, keeping its topology (one Shape::topologyId() for its lifetime), for the tests and
// documentation of deforming meshes and motion blur.
//
//   {"type": "test_deforming_grid", "size": 2, "divisions": 8, "velocity": [1, 0, 0], "wave": 0.1}
//
// The grid lies in z = 0 over [-size/2, size/2]^2, facing +z. At time t (seconds) the vertex at
// rest position (x, y, 0) is at (x, y, wave sin(2 pi (x + t))) + velocity t.

#include <engine/geometry.h>
#include <engine/plugin.h>
#include <engine/properties.h>

#include <cmath>

namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

class DeformingGrid final : public engine::Geometry {
public:
    DeformingGrid(float size, int divisions, glm::vec3 velocity, float wave)
        : velocity_(velocity), wave_(wave), topologyId_(engine::newTopologyId()) {
        const int n = divisions + 1;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                rest_.push_back({size * (float(i) / float(divisions) - 0.5f), size * (float(j) / float(divisions) - 0.5f)});
                uvs_.push_back({float(i) / float(divisions), float(j) / float(divisions)});
            }
        for (int j = 0; j < divisions; ++j)
            for (int i = 0; i < divisions; ++i) {
                const auto corner = std::uint32_t(j * n + i), above = corner + std::uint32_t(n);
                indices_.insert(indices_.end(), {corner, corner + 1, above + 1, corner, above + 1, above});
            }
    }

    bool isAnimated() const override { return true; }

    std::shared_ptr<const engine::Shape> evaluate(double time) const override {
        const auto t = float(time);
        engine::TriangleMesh mesh;
        mesh.uvs = uvs_;
        mesh.indices = indices_;
        for (const glm::vec2& rest : rest_) {
            const float phase = kTwoPi * (rest.x + t);
            mesh.positions.push_back(glm::vec3(rest, wave_ * std::sin(phase)) + velocity_ * t);
            // The surface is z = wave sin(2 pi (x + t)): its normal is (-dz/dx, 0, 1), normalized.
            mesh.normals.push_back(glm::normalize(glm::vec3(-wave_ * kTwoPi * std::cos(phase), 0.0f, 1.0f)));
        }
        return std::make_shared<engine::MeshShape>(std::move(mesh), topologyId_);
    }

private:
    std::vector<glm::vec2> rest_;
    std::vector<glm::vec2> uvs_;
    std::vector<std::uint32_t> indices_;
    glm::vec3 velocity_;
    float wave_;
    std::uint64_t topologyId_;
};

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>(
        "test_deforming_grid", "a grid whose vertices move with time (test only)",
        [](const engine::Properties& p, engine::HostServices&) {
            return std::make_shared<DeformingGrid>(p.get<float>("size", 1.0f, engine::Range::positive()),
                                                   p.get<int>("divisions", 8, engine::Range{1, 4096}),
                                                   p.get<glm::vec3>("velocity", glm::vec3(0.0f)), p.get<float>("wave", 0.0f));
        });
}

}  // namespace

ENGINE_PLUGIN("test_deforming", "A deforming grid for the motion tests", registerTypes)

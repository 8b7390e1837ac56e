// Skinned vertex positions of the "character" geometry against an independent reference: this
// file reads the glTF JSON itself (nlohmann-json and the tests' own base64 decoder, not tinygltf), and
// applies the glTF 2.0 formulas in double precision with recursion over the node tree, where
// the plugin uses floats, flat arrays and one forward pass:
//
//   node matrix      = T * R * S (or the node's matrix), animated T/R/S sampled linearly
//                      (rotation: SLERP), world = parent world * node matrix
//   skinned vertex   = sum_i w_i * world(joint_i) * inverseBind_i * v   (weights normalised)
//   morphed vertex   = world(node) * (v + sum_t w_t * delta_t)          (weights animated linearly)

#include "character_test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace {

using json = nlohmann::json;
using character_test::decodeBase64;

// A glTF file with data-URI buffers, read the plain way.
class ReferenceGltf {
public:
    explicit ReferenceGltf(const std::filesystem::path& file) {
        std::ifstream in(file);
        doc_ = json::parse(in);
        for (const json& buffer : doc_["buffers"]) {
            const std::string uri = buffer["uri"];
            if (uri.starts_with("data:")) {
                buffers_.push_back(decodeBase64(uri.substr(uri.find(',') + 1)));
            } else {
                std::ifstream bin(file.parent_path() / uri, std::ios::binary);
                buffers_.emplace_back(std::istreambuf_iterator<char>(bin), std::istreambuf_iterator<char>());
            }
        }
    }

    // Accessor elements as doubles (floats, or unsigned integers as they are).
    std::vector<double> accessor(int index) const {
        const json& a = doc_["accessors"][std::size_t(index)];
        const json& view = doc_["bufferViews"][std::size_t(a["bufferView"])];
        const std::map<std::string, int> components{{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
        const int n = components.at(a["type"]);
        const int type = a["componentType"];
        const std::size_t size = type == 5126 ? 4 : type == 5123 ? 2 : 1;
        const std::size_t stride = view.value("byteStride", std::size_t(n) * size);
        const unsigned char* base = buffers_[std::size_t(view["buffer"])].data() + view.value("byteOffset", 0) + a.value("byteOffset", 0);
        std::vector<double> out;
        for (std::size_t i = 0; i < std::size_t(a["count"]); ++i)
            for (int c = 0; c < n; ++c) {
                const unsigned char* p = base + i * stride + std::size_t(c) * size;
                if (type == 5126) {
                    float f;
                    std::memcpy(&f, p, 4);
                    out.push_back(f);
                } else if (type == 5123) {
                    std::uint16_t u;
                    std::memcpy(&u, p, 2);
                    out.push_back(u);
                } else {
                    out.push_back(*p);
                }
            }
        return out;
    }

    // The node's matrix at clip time t of animation 0.
    glm::dmat4 localMatrix(int node, double t) const {
        const json& n = doc_["nodes"][std::size_t(node)];
        if (n.contains("matrix")) {
            glm::dmat4 m;
            for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = n["matrix"][std::size_t(i)];
            return m;
        }
        glm::dvec3 translation(0.0), scale(1.0);
        glm::dquat rotation(1.0, 0.0, 0.0, 0.0);
        if (n.contains("translation")) translation = {n["translation"][0], n["translation"][1], n["translation"][2]};
        if (n.contains("scale")) scale = {n["scale"][0], n["scale"][1], n["scale"][2]};
        if (n.contains("rotation")) rotation = glm::dquat(n["rotation"][3], n["rotation"][0], n["rotation"][1], n["rotation"][2]);
        const json& animation = doc_["animations"][0];
        for (const json& channel : animation["channels"]) {
            if (channel["target"]["node"] != node || channel["target"]["path"] == "weights") continue;
            const json& sampler = animation["samplers"][std::size_t(channel["sampler"])];
            EXPECT_EQ(sampler.value("interpolation", "LINEAR"), "LINEAR");
            const std::vector<double> times = accessor(sampler["input"]), values = accessor(sampler["output"]);
            std::size_t k = 0;
            while (k + 2 < times.size() && times[k + 1] <= t) ++k;
            const double s = std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
            const std::string path = channel["target"]["path"];
            if (path == "rotation") {
                const glm::dquat a(values[4 * k + 3], values[4 * k], values[4 * k + 1], values[4 * k + 2]);
                glm::dquat b(values[4 * k + 7], values[4 * k + 4], values[4 * k + 5], values[4 * k + 6]);
                // glTF: spherical linear interpolation along the shorter arc.
                double d = glm::dot(a, b);
                if (d < 0.0) b = -b, d = -d;
                const double theta = std::acos(std::min(1.0, d));
                rotation = theta < 1e-9 ? a : a * (std::sin((1.0 - s) * theta) / std::sin(theta)) + b * (std::sin(s * theta) / std::sin(theta));
                rotation = glm::normalize(rotation);
            } else {
                const glm::dvec3 a(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
                const glm::dvec3 b(values[3 * k + 3], values[3 * k + 4], values[3 * k + 5]);
                (path == "translation" ? translation : scale) = a + s * (b - a);
            }
        }
        glm::dmat4 m = glm::mat4_cast(rotation);
        m[0] *= scale.x;
        m[1] *= scale.y;
        m[2] *= scale.z;
        m[3] = glm::dvec4(translation, 1.0);
        return m;
    }

    glm::dmat4 worldMatrix(int node, double t) const {
        for (std::size_t parent = 0; parent < doc_["nodes"].size(); ++parent)
            for (const json& child : doc_["nodes"][parent].value("children", json::array()))
                if (child == node) return worldMatrix(int(parent), t) * localMatrix(node, t);
        return localMatrix(node, t);
    }

    double clipStart() const {
        double start = 1e30;
        for (const json& sampler : doc_["animations"][0]["samplers"]) start = std::min(start, accessor(sampler["input"]).front());
        return start;
    }

    // The skinned positions of the first skinned node's first primitive at clip time t.
    std::vector<glm::dvec3> skinnedPositions(double t) const {
        int meshNode = 0;
        while (!doc_["nodes"][std::size_t(meshNode)].contains("skin")) ++meshNode;
        const json& node = doc_["nodes"][std::size_t(meshNode)];
        const json& skin = doc_["skins"][std::size_t(node["skin"])];
        const json& attributes = doc_["meshes"][std::size_t(node["mesh"])]["primitives"][0]["attributes"];
        const std::vector<double> positions = accessor(attributes["POSITION"]), joints = accessor(attributes["JOINTS_0"]),
                                  weights = accessor(attributes["WEIGHTS_0"]), inverseBind = accessor(skin["inverseBindMatrices"]);
        std::vector<glm::dmat4> palette;
        for (std::size_t k = 0; k < skin["joints"].size(); ++k) {
            glm::dmat4 b;
            for (int i = 0; i < 16; ++i) b[i / 4][i % 4] = inverseBind[16 * k + std::size_t(i)];
            palette.push_back(worldMatrix(skin["joints"][k], t) * b);
        }
        std::vector<glm::dvec3> out;
        for (std::size_t v = 0; v < positions.size() / 3; ++v) {
            const glm::dvec4 p(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2], 1.0);
            glm::dvec4 sum(0.0);
            double total = 0.0;
            for (int i = 0; i < 4; ++i) {
                const double w = weights[4 * v + std::size_t(i)];
                sum += w * (palette[std::size_t(joints[4 * v + std::size_t(i)])] * p);
                total += w;
            }
            out.push_back(glm::dvec3(sum) / total);
        }
        return out;
    }

    // The positions of node 0's mesh (unskinned, with morph targets) at clip time t.
    std::vector<glm::dvec3> morphedPositions(double t) const {
        const json& primitive = doc_["meshes"][std::size_t(doc_["nodes"][0]["mesh"])]["primitives"][0];
        const std::vector<double> base = accessor(primitive["attributes"]["POSITION"]);
        const std::size_t targets = primitive["targets"].size();
        // The weights: the mesh's, replaced by animation 0's "weights" channel (linear).
        std::vector<double> weights = doc_["meshes"][0].value("weights", std::vector<double>(targets, 0.0));
        for (const json& channel : doc_["animations"][0]["channels"]) {
            if (channel["target"]["path"] != "weights") continue;
            const json& sampler = doc_["animations"][0]["samplers"][std::size_t(channel["sampler"])];
            const std::vector<double> times = accessor(sampler["input"]), values = accessor(sampler["output"]);
            std::size_t k = 0;
            while (k + 2 < times.size() && times[k + 1] <= t) ++k;
            const double s = std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
            for (std::size_t i = 0; i < targets; ++i) weights[i] = values[k * targets + i] + s * (values[(k + 1) * targets + i] - values[k * targets + i]);
        }
        std::vector<glm::dvec3> out;
        const glm::dmat4 world = worldMatrix(0, t);
        for (std::size_t v = 0; v < base.size() / 3; ++v) {
            glm::dvec3 p(base[3 * v], base[3 * v + 1], base[3 * v + 2]);
            for (std::size_t i = 0; i < targets; ++i) {
                const std::vector<double> delta = accessor(primitive["targets"][i]["POSITION"]);
                p += weights[i] * glm::dvec3(delta[3 * v], delta[3 * v + 1], delta[3 * v + 2]);
            }
            out.push_back(glm::dvec3(world * glm::dvec4(p, 1.0)));
        }
        return out;
    }

private:
    json doc_;
    std::vector<std::vector<unsigned char>> buffers_;
};

enum class Deformation { Skinned, Morphed };

void expectMatchesReference(const std::string& model, std::initializer_list<double> sceneTimes, Deformation deformation = Deformation::Skinned,
                            double tolerance = 1e-5) {
    const std::filesystem::path file = character_test::dataFile(model + "/" + model + ".gltf");
    const ReferenceGltf reference(file);
    auto expectedAt = [&](double t) {
        return deformation == Deformation::Skinned ? reference.skinnedPositions(t) : reference.morphedPositions(t);
    };
    const auto geometry = character_test::createCharacter("{\"type\": \"character\", \"file\": \"" + file.string() + "\"}");
    for (double time : sceneTimes) {
        const auto shape = geometry->evaluate(time);
        const engine::TriangleMesh* mesh = shape->triangles();
        ASSERT_NE(mesh, nullptr);
        const std::vector<glm::dvec3> expected = expectedAt(reference.clipStart() + time);
        ASSERT_EQ(mesh->positions.size(), expected.size());
        const std::vector<glm::dvec3> first = expectedAt(reference.clipStart());
        double moved = 0.0;
        for (std::size_t v = 0; v < expected.size(); ++v) {
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(mesh->positions[v][c], expected[v][c], tolerance) << model << " vertex " << v << " at t = " << time;
            moved = std::max(moved, glm::length(expected[v] - first[v]));
        }
        if (time > 0.0) {
            EXPECT_GT(moved, 0.05) << "the pose at t = " << time << " must differ from the first one to test anything";
        }
    }
}

}  // namespace

TEST(GltfSkinning, SimpleSkinMatchesTheGltfFormulasInDoublePrecision) {
    expectMatchesReference("SimpleSkin", {0.0, 0.8, 1.3, 3.4, 4.95});
}

TEST(GltfSkinning, RiggedSimpleMatchesTheGltfFormulasInDoublePrecision) {
    expectMatchesReference("RiggedSimple", {0.0, 0.53, 1.1, 1.9});
}

// The cube is scaled by 100 by its node: 1e-5 of its unit size is 1e-3 in the result.
TEST(GltfMorphTargets, AnimatedMorphCubeMatchesTheGltfFormulasInDoublePrecision) {
    expectMatchesReference("AnimatedMorphCube", {0.0, 0.7, 1.9, 3.1}, Deformation::Morphed, 1e-3);
}

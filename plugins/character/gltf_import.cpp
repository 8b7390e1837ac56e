// glTF 2.0 through tinygltf. tinygltf parses the JSON and decodes the buffers; everything the
// runtime relies on (accessor bounds, index ranges, joint indices, finite keys) is checked
// here, because tinygltf checks little of it and a bad index would read out of bounds later.

#include "gltf_import.h"

#include <engine/error.h>
#include <engine/image.h>

#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
// External images are read by readGltfTexture(), through the engine's image I/O.
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <string_view>

namespace character {

namespace {

namespace fs = std::filesystem;

// Accessors without a buffer view (all zeros) are refused past this many elements before allocating.
constexpr std::size_t kMaxElements = std::size_t(1) << 26;

// Images are decoded only when a texture is made (readGltfTexture). tinygltf hands over the
// bytes of data URIs here, which are kept as they are; those of buffer views stay in the buffer
// (tinygltf passes them without checking that the view fits in its buffer).
bool keepEncodedImage(tinygltf::Image* image, int, std::string*, std::string*, int, int, const unsigned char* bytes, int size, void*) {
    if (image->bufferView < 0) {
        image->image.assign(bytes, bytes + size);
        image->as_is = true;
    }
    return true;
}

std::string lowercase(std::string text) {
    for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
    return text;
}

// The image of texture `texture`, after checking that both exist; throws engine::Error naming them.
const tinygltf::Image& textureImage(const tinygltf::Model& model, int texture) {
    if (texture < 0 || std::size_t(texture) >= model.textures.size())
        throw engine::Error("texture " + std::to_string(texture) + " does not exist (the file has " + std::to_string(model.textures.size()) + ")");
    const int source = model.textures[std::size_t(texture)].source;
    if (source < 0 || std::size_t(source) >= model.images.size())
        throw engine::Error("texture " + std::to_string(texture) + ": image " + std::to_string(source) + " does not exist (the file has " +
                            std::to_string(model.images.size()) + ")");
    return model.images[std::size_t(source)];
}

class Importer {
public:
    Importer(const fs::path& file, const tinygltf::Model& model) : file_(file.string()), model_(model) {}

    CharacterAsset run() {
        buildSkeleton();
        for (std::size_t j = 0; j < asset_.skeleton.size(); ++j) {
            const tinygltf::Node& node = model_.nodes[std::size_t(nodeOfJoint_[j])];
            if (node.mesh >= 0) importMesh(node, std::uint32_t(j));
        }
        for (std::size_t a = 0; a < model_.animations.size(); ++a) importAnimation(a);
        return std::move(asset_);
    }

private:
    [[noreturn]] void fail(const std::string& element, const std::string& message) const {
        throw engine::Error(file_ + ": " + element + ": " + message);
    }

    // Nodes of the scene, parents before children (a depth-first pass with an explicit stack).
    void buildSkeleton() {
        const std::size_t nodeCount = model_.nodes.size();
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
            if (std::size_t(scene) >= model_.scenes.size()) fail("scene", "default scene " + std::to_string(scene) + " does not exist");
            roots = model_.scenes[std::size_t(scene)].nodes;
        } else {
            std::vector<bool> isChild(nodeCount, false);
            for (const tinygltf::Node& node : model_.nodes)
                for (int child : node.children)
                    if (child >= 0 && std::size_t(child) < nodeCount) isChild[std::size_t(child)] = true;
            for (std::size_t n = 0; n < nodeCount; ++n)
                if (!isChild[n]) roots.push_back(int(n));
        }
        jointOfNode_.assign(nodeCount, -1);
        std::vector<std::pair<int, int>> stack;  // (node, parent joint)
        for (auto root = roots.rbegin(); root != roots.rend(); ++root) stack.push_back({*root, -1});
        Skeleton& skeleton = asset_.skeleton;
        while (!stack.empty()) {
            const auto [n, parent] = stack.back();
            stack.pop_back();
            if (n < 0 || std::size_t(n) >= nodeCount) fail("node " + std::to_string(n), "no such node (the file has " + std::to_string(nodeCount) + ")");
            if (jointOfNode_[std::size_t(n)] >= 0) fail("node " + std::to_string(n), "has more than one parent, or is its own ancestor");
            const tinygltf::Node& node = model_.nodes[std::size_t(n)];
            const int joint = int(skeleton.size());
            jointOfNode_[std::size_t(n)] = joint;
            nodeOfJoint_.push_back(n);
            skeleton.names.push_back(node.name.empty() ? "node " + std::to_string(n) : node.name);
            skeleton.parents.push_back(parent);
            skeleton.rest.push_back(restTransform(node, n));
            for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) stack.push_back({*child, joint});
        }
    }

    JointTransform restTransform(const tinygltf::Node& node, int n) const {
        JointTransform t;
        const std::string element = "node " + std::to_string(n);
        if (node.matrix.size() == 16) {
            glm::mat4 m;
            for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(node.matrix[std::size_t(i)]);
            // Decomposed into T R S (glTF allows only such matrices on nodes: no shear).
            t.translation = glm::vec3(m[3]);
            t.scale = {glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])), glm::length(glm::vec3(m[2]))};
            if (glm::determinant(glm::mat3(m)) < 0.0f) t.scale.x = -t.scale.x;
            if (t.scale.x == 0.0f || t.scale.y == 0.0f || t.scale.z == 0.0f) fail(element, "matrix has a zero scale");
            t.rotation = glm::normalize(glm::quat_cast(glm::mat3(glm::vec3(m[0]) / t.scale.x, glm::vec3(m[1]) / t.scale.y,
                                                                 glm::vec3(m[2]) / t.scale.z)));
        } else {
            if (node.translation.size() == 3) t.translation = {float(node.translation[0]), float(node.translation[1]), float(node.translation[2])};
            if (node.rotation.size() == 4)
                t.rotation = glm::normalize(glm::quat(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]), float(node.rotation[2])));
            if (node.scale.size() == 3) t.scale = {float(node.scale[0]), float(node.scale[1]), float(node.scale[2])};
        }
        const glm::vec4 q(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w);
        if (!std::isfinite(glm::dot(t.translation, t.translation) + glm::dot(q, q) + glm::dot(t.scale, t.scale)))
            fail(element, "transform is not finite");
        return t;
    }

    // An accessor's elements as doubles, `components` per element, after checking that it
    // lies inside its buffer view and the view inside its buffer. Integer components that are
    // `normalized` (or when `normalize` asks, as for weights and uvs) map to [0, 1].
    std::vector<double> read(int index, const std::string& element, std::initializer_list<int> types, bool normalize = false) const {
        const std::string where = element + " (accessor " + std::to_string(index) + ")";
        if (index < 0 || std::size_t(index) >= model_.accessors.size()) fail(element, "accessor " + std::to_string(index) + " does not exist");
        const tinygltf::Accessor& accessor = model_.accessors[std::size_t(index)];
        if (std::find(types.begin(), types.end(), accessor.type) == types.end()) fail(where, "has the wrong type for this use");
        if (accessor.sparse.isSparse) fail(where, "sparse accessors are not supported");
        const int components = tinygltf::GetNumComponentsInType(std::uint32_t(accessor.type));
        const int componentSize = tinygltf::GetComponentSizeInBytes(std::uint32_t(accessor.componentType));
        if (components <= 0 || componentSize <= 0) fail(where, "has an unknown type or component type");
        if (accessor.bufferView < 0) {
            // All zeros, by the specification; a count no buffer backs is still bounded.
            if (accessor.count > kMaxElements) fail(where, std::to_string(accessor.count) + " elements is more than the " + std::to_string(kMaxElements) + " supported");
            return std::vector<double>(accessor.count * std::size_t(components), 0.0);
        }
        if (std::size_t(accessor.bufferView) >= model_.bufferViews.size()) fail(where, "buffer view " + std::to_string(accessor.bufferView) + " does not exist");
        const tinygltf::BufferView& view = model_.bufferViews[std::size_t(accessor.bufferView)];
        if (view.buffer < 0 || std::size_t(view.buffer) >= model_.buffers.size()) fail(where, "buffer " + std::to_string(view.buffer) + " does not exist");
        const tinygltf::Buffer& buffer = model_.buffers[std::size_t(view.buffer)];
        if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
            fail(where, "buffer view " + std::to_string(accessor.bufferView) + " (bytes " + std::to_string(view.byteOffset) + " + " +
                            std::to_string(view.byteLength) + ") lies past the end of buffer " + std::to_string(view.buffer) + " (" +
                            std::to_string(buffer.data.size()) + " bytes): truncated?");
        const std::size_t elementSize = std::size_t(components) * std::size_t(componentSize);
        const std::size_t stride = view.byteStride ? view.byteStride : elementSize;
        // byteOffset + (count - 1) stride + elementSize <= byteLength, written so as not to overflow.
        const bool fits = accessor.count == 0 ||
                          (stride >= elementSize && accessor.byteOffset <= view.byteLength && elementSize <= view.byteLength - accessor.byteOffset &&
                           accessor.count - 1 <= (view.byteLength - accessor.byteOffset - elementSize) / stride);
        if (!fits)
            fail(where, std::to_string(accessor.count) + " elements from byte " + std::to_string(accessor.byteOffset) +
                            " do not fit in buffer view " + std::to_string(accessor.bufferView) + " (" + std::to_string(view.byteLength) + " bytes)");
        std::vector<double> values(accessor.count * std::size_t(components));
        const unsigned char* base = buffer.data.data() + view.byteOffset + accessor.byteOffset;
        const bool toUnit = accessor.normalized || normalize;
        for (std::size_t i = 0; i < accessor.count; ++i)
            for (int c = 0; c < components; ++c)
                values[i * std::size_t(components) + std::size_t(c)] =
                    component(base + i * stride + std::size_t(c) * std::size_t(componentSize), accessor.componentType, toUnit);
        return values;
    }

    static double component(const unsigned char* p, int type, bool toUnit) {
        // memcpy: the buffer need not be aligned for the component type.
        auto load = [p]<class T>(T) { T v; std::memcpy(&v, p, sizeof v); return v; };
        switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return load(float{});
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load(std::uint8_t{}) / (toUnit ? 255.0 : 1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load(std::uint16_t{}) / (toUnit ? 65535.0 : 1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return double(load(std::uint32_t{}));
        case TINYGLTF_COMPONENT_TYPE_BYTE: return toUnit ? std::max(load(std::int8_t{}) / 127.0, -1.0) : load(std::int8_t{});
        case TINYGLTF_COMPONENT_TYPE_SHORT: return toUnit ? std::max(load(std::int16_t{}) / 32767.0, -1.0) : load(std::int16_t{});
        // Not in glTF 2.0 but accepted by tinygltf: 4 bytes each.
        case TINYGLTF_COMPONENT_TYPE_INT: return double(load(std::int32_t{}));
        default: return load(double{});  // TINYGLTF_COMPONENT_TYPE_DOUBLE, the one other size read() lets through
        }
    }

    std::size_t count(int accessor, const std::string& element) const {
        if (accessor < 0 || std::size_t(accessor) >= model_.accessors.size()) fail(element, "accessor " + std::to_string(accessor) + " does not exist");
        return model_.accessors[std::size_t(accessor)].count;
    }

    void requireFinite(const std::vector<double>& values, const std::string& element) const {
        for (std::size_t i = 0; i < values.size(); ++i)
            if (!std::isfinite(values[i])) fail(element, "value " + std::to_string(i) + " is not finite");
    }

    std::uint32_t materialSlot(int material) {
        if (material >= 0 && std::size_t(material) >= model_.materials.size()) fail("material " + std::to_string(material), "does not exist");
        if (slotOfMaterial_.empty()) slotOfMaterial_.assign(model_.materials.size() + 1, -1);
        int& slot = slotOfMaterial_[material < 0 ? model_.materials.size() : std::size_t(material)];
        if (slot < 0) {
            slot = int(asset_.materials.size());
            MaterialDescription description{"default", glm::vec3(1.0f)};
            if (material >= 0) {
                const tinygltf::Material& m = model_.materials[std::size_t(material)];
                description.name = m.name.empty() ? "material " + std::to_string(material) : m.name;
                const std::vector<double>& factor = m.pbrMetallicRoughness.baseColorFactor;
                if (factor.size() >= 3) description.baseColor = {float(factor[0]), float(factor[1]), float(factor[2])};
                const tinygltf::TextureInfo& texture = m.pbrMetallicRoughness.baseColorTexture;
                if (texture.index >= 0) {
                    const std::string element = "material " + std::to_string(material) + " baseColorTexture";
                    try {
                        textureImage(model_, texture.index);
                    } catch (const engine::Error& e) {
                        fail(element, e.what());
                    }
                    if (texture.texCoord != 0) fail(element, "uses TEXCOORD_" + std::to_string(texture.texCoord) + "; only TEXCOORD_0 is imported");
                    description.baseColorTexture = texture.index;
                }
            }
            asset_.materials.push_back(description);
        }
        return std::uint32_t(slot);
    }

    void importMesh(const tinygltf::Node& node, std::uint32_t nodeJoint) {
        const std::string meshElement = "mesh " + std::to_string(node.mesh);
        if (std::size_t(node.mesh) >= model_.meshes.size()) fail(meshElement, "does not exist");
        const tinygltf::Skin* skin = nullptr;
        if (node.skin >= 0) {
            if (std::size_t(node.skin) >= model_.skins.size()) fail("skin " + std::to_string(node.skin), "does not exist");
            skin = &model_.skins[std::size_t(node.skin)];
        }
        const tinygltf::Mesh& mesh = model_.meshes[std::size_t(node.mesh)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& primitive = mesh.primitives[p];
            const std::string element = meshElement + " primitive " + std::to_string(p);
            if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != -1) fail(element, "only triangles are supported");
            SkinnedMesh out;
            auto attribute = [&](const char* name) {
                const auto found = primitive.attributes.find(name);
                return found == primitive.attributes.end() ? -1 : found->second;
            };
            const int positionAccessor = attribute("POSITION");
            if (positionAccessor < 0) fail(element, "has no POSITION");
            const std::vector<double> positions = read(positionAccessor, element + " POSITION", {TINYGLTF_TYPE_VEC3});
            requireFinite(positions, element + " POSITION");
            const std::size_t n = positions.size() / 3;
            if (n >= std::size_t(std::numeric_limits<std::uint32_t>::max())) fail(element, "has too many vertices");
            for (std::size_t v = 0; v < n; ++v) out.positions.push_back({float(positions[3 * v]), float(positions[3 * v + 1]), float(positions[3 * v + 2])});
            auto perVertex = [&](const char* name, std::initializer_list<int> types, bool normalize) -> std::vector<double> {
                const int accessor = attribute(name);
                if (accessor < 0) return {};
                if (const std::size_t elements = count(accessor, element + " " + name); elements != n)
                    fail(element + " " + name, std::to_string(elements) + " elements for " + std::to_string(n) + " vertices");
                std::vector<double> values = read(accessor, element + " " + name, types, normalize);
                requireFinite(values, element + " " + name);
                return values;
            };
            const std::vector<double> normals = perVertex("NORMAL", {TINYGLTF_TYPE_VEC3}, false);
            for (std::size_t v = 0; v < normals.size() / 3; ++v)
                out.normals.push_back(glm::normalize(glm::vec3(float(normals[3 * v]), float(normals[3 * v + 1]), float(normals[3 * v + 2]))));
            // glTF's v runs down the image, the engine's up.
            const std::vector<double> uvs = perVertex("TEXCOORD_0", {TINYGLTF_TYPE_VEC2}, true);
            for (std::size_t v = 0; v < uvs.size() / 2; ++v) out.uvs.push_back({float(uvs[2 * v]), 1.0f - float(uvs[2 * v + 1])});
            if (primitive.indices >= 0) {
                const std::vector<double> indices = read(primitive.indices, element + " indices", {TINYGLTF_TYPE_SCALAR});
                for (std::size_t i = 0; i < indices.size(); ++i) {
                    if (!(indices[i] >= 0.0 && indices[i] < double(n)))
                        fail(element + " indices", "index " + std::to_string(i) + " (" + std::to_string(indices[i]) + ") is past the " + std::to_string(n) + " vertices");
                    out.indices.push_back(std::uint32_t(indices[i]));
                }
            } else {
                for (std::size_t v = 0; v < n; ++v) out.indices.push_back(std::uint32_t(v));
            }
            if (out.indices.size() % 3 != 0) fail(element, std::to_string(out.indices.size()) + " indices do not make whole triangles");
            importInfluences(out, skin, node.skin, nodeJoint,
                             {perVertex("JOINTS_0", {TINYGLTF_TYPE_VEC4}, false), perVertex("JOINTS_1", {TINYGLTF_TYPE_VEC4}, false)},
                             {perVertex("WEIGHTS_0", {TINYGLTF_TYPE_VEC4}, true), perVertex("WEIGHTS_1", {TINYGLTF_TYPE_VEC4}, true)}, element);
            importMorphTargets(out, primitive, mesh, nodeJoint, element);
            out.materialSlot = materialSlot(primitive.material);
            asset_.meshes.push_back(std::move(out));
        }
    }

    void importMorphTargets(SkinnedMesh& out, const tinygltf::Primitive& primitive, const tinygltf::Mesh& mesh, std::uint32_t nodeJoint,
                            const std::string& element) {
        if (primitive.targets.empty()) return;
        MorphTargets& morph = out.morph;
        const std::size_t n = out.positions.size();
        morph.count = std::uint32_t(primitive.targets.size());
        morph.joint = nodeJoint;
        bool normals = !out.normals.empty();
        for (const auto& target : primitive.targets) normals = normals && target.count("NORMAL");
        for (std::size_t t = 0; t < primitive.targets.size(); ++t) {
            const std::string targetElement = element + " target " + std::to_string(t);
            auto deltas = [&](const char* name, std::vector<glm::vec3>& into) {
                const auto found = primitive.targets[t].find(name);
                if (found == primitive.targets[t].end()) {
                    into.insert(into.end(), n, glm::vec3(0.0f));
                    return;
                }
                if (const std::size_t elements = count(found->second, targetElement + " " + name); elements != n)
                    fail(targetElement + " " + name, std::to_string(elements) + " elements for " + std::to_string(n) + " vertices");
                const std::vector<double> values = read(found->second, targetElement + " " + name, {TINYGLTF_TYPE_VEC3});
                requireFinite(values, targetElement + " " + name);
                for (std::size_t v = 0; v < n; ++v) into.push_back({float(values[3 * v]), float(values[3 * v + 1]), float(values[3 * v + 2])});
            };
            deltas("POSITION", morph.positionDeltas);
            if (normals) deltas("NORMAL", morph.normalDeltas);
        }
        morph.defaultWeights.assign(morph.count, 0.0f);
        if (!mesh.weights.empty()) {
            if (mesh.weights.size() != morph.count)
                fail(element, std::to_string(mesh.weights.size()) + " mesh weights for " + std::to_string(morph.count) + " morph targets");
            for (std::size_t t = 0; t < morph.count; ++t) morph.defaultWeights[t] = float(mesh.weights[t]);
        }
        morphTargetsOfJoint_[nodeJoint] = morph.count;
    }

    // The palette is the skin's joints and, last, the mesh's own node, which unskinned meshes
    // and vertices of all-zero weight follow. joints[s] and weights[s] are the sets JOINTS_s and
    // WEIGHTS_s (s = 0, 1; empty when absent); all 8 weights of a vertex are normalised together.
    // The second set is kept only if some vertex gives it a weight, so that meshes that need 4
    // influences are skinned by the 4-influence path.
    void importInfluences(SkinnedMesh& out, const tinygltf::Skin* skin, int skinIndex, std::uint32_t nodeJoint,
                          const std::vector<double> (&joints)[2], const std::vector<double> (&weights)[2], const std::string& element) {
        const std::size_t n = out.positions.size();
        std::size_t skinJoints = 0;
        if (skin && !joints[0].empty() && !weights[0].empty()) {
            const std::string skinElement = "skin " + std::to_string(skinIndex);
            skinJoints = skin->joints.size();
            if (skinJoints == 0 || skinJoints >= 0xffff) fail(skinElement, "has " + std::to_string(skinJoints) + " joints");
            for (std::size_t k = 0; k < skinJoints; ++k) {
                const int node = skin->joints[k];
                if (node < 0 || std::size_t(node) >= jointOfNode_.size() || jointOfNode_[std::size_t(node)] < 0)
                    fail(skinElement, "joint " + std::to_string(k) + " is node " + std::to_string(node) + ", which is not in the scene");
                out.palette.push_back(std::uint32_t(jointOfNode_[std::size_t(node)]));
            }
            if (skin->inverseBindMatrices >= 0) {
                const std::vector<double> m = read(skin->inverseBindMatrices, skinElement + " inverseBindMatrices", {TINYGLTF_TYPE_MAT4});
                requireFinite(m, skinElement + " inverseBindMatrices");
                if (m.size() / 16 < skinJoints) fail(skinElement, std::to_string(m.size() / 16) + " inverse bind matrices for " + std::to_string(skinJoints) + " joints");
                for (std::size_t k = 0; k < skinJoints; ++k) {
                    glm::mat4 b;
                    for (int i = 0; i < 16; ++i) b[i / 4][i % 4] = float(m[16 * k + std::size_t(i)]);
                    out.inverseBind.push_back(b);
                }
            } else {
                out.inverseBind.assign(skinJoints, glm::mat4(1.0f));
            }
        }
        out.palette.push_back(nodeJoint);
        out.inverseBind.push_back(glm::mat4(1.0f));
        const auto ownNode = std::uint16_t(skinJoints);
        const int sets = skinJoints > 0 && !joints[1].empty() && !weights[1].empty() ? 2 : 1;
        bool secondSetUsed = false;
        for (std::size_t v = 0; v < n; ++v) {
            glm::u16vec4 j[2] = {glm::u16vec4(ownNode, 0, 0, 0), glm::u16vec4(0)};
            glm::vec4 w[2] = {glm::vec4(1.0f, 0.0f, 0.0f, 0.0f), glm::vec4(0.0f)};
            if (skinJoints > 0) {
                glm::vec4 raw[2] = {glm::vec4(0.0f), glm::vec4(0.0f)};
                double sum = 0.0;
                for (int s = 0; s < sets; ++s) {
                    const std::string set = std::to_string(s);
                    for (int i = 0; i < 4; ++i) {
                        raw[s][i] = float(weights[s][4 * v + std::size_t(i)]);
                        if (raw[s][i] < 0.0f) fail(element + " WEIGHTS_" + set, "vertex " + std::to_string(v) + " has a negative weight");
                        sum += raw[s][i];
                        const double joint = joints[s][4 * v + std::size_t(i)];
                        // A joint index of zero weight is never read, but must still name a joint.
                        if (!(joint >= 0.0 && joint < double(skinJoints)))
                            fail(element + " JOINTS_" + set, "vertex " + std::to_string(v) + " names joint " + std::to_string(std::size_t(joint)) +
                                                                 ", past the skin's " + std::to_string(skinJoints) + " joints");
                        j[s][i] = std::uint16_t(joint);
                    }
                }
                if (sum > 0.0) {
                    w[0] = raw[0] / float(sum);
                    w[1] = raw[1] / float(sum);
                    secondSetUsed = secondSetUsed || raw[1] != glm::vec4(0.0f);
                } else {
                    j[0] = glm::u16vec4(ownNode, 0, 0, 0);
                }
            }
            out.joints.push_back(j[0]);
            out.weights.push_back(w[0]);
            out.moreJoints.push_back(j[1]);
            out.moreWeights.push_back(w[1]);
        }
        if (!secondSetUsed) {
            out.moreJoints = {};
            out.moreWeights = {};
        }
    }

    void importAnimation(std::size_t a) {
        const tinygltf::Animation& animation = model_.animations[a];
        Clip clip;
        clip.name = animation.name.empty() ? "animation " + std::to_string(a) : animation.name;
        clip.start = std::numeric_limits<float>::infinity();
        clip.end = -std::numeric_limits<float>::infinity();
        for (std::size_t c = 0; c < animation.channels.size(); ++c) {
            const tinygltf::AnimationChannel& source = animation.channels[c];
            const std::string element = "animation " + std::to_string(a) + " channel " + std::to_string(c);
            Channel channel;
            const bool weights = source.target_path == "weights";  // morph target weights: a WeightChannel
            if (source.target_path == "translation") channel.target = ChannelTarget::Translation;
            else if (source.target_path == "rotation") channel.target = ChannelTarget::Rotation;
            else if (source.target_path == "scale") channel.target = ChannelTarget::Scale;
            else if (!weights) fail(element, "unknown target path \"" + source.target_path + "\"");
            if (source.target_node < 0 || std::size_t(source.target_node) >= jointOfNode_.size() || jointOfNode_[std::size_t(source.target_node)] < 0)
                fail(element, "targets node " + std::to_string(source.target_node) + ", which is not in the scene");
            channel.joint = std::uint32_t(jointOfNode_[std::size_t(source.target_node)]);
            if (source.sampler < 0 || std::size_t(source.sampler) >= animation.samplers.size())
                fail(element, "sampler " + std::to_string(source.sampler) + " does not exist");
            const tinygltf::AnimationSampler& sampler = animation.samplers[std::size_t(source.sampler)];
            const std::string samplerElement = "animation " + std::to_string(a) + " sampler " + std::to_string(source.sampler);
            if (sampler.interpolation == "STEP") channel.interpolation = Interpolation::Step;
            else if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty()) channel.interpolation = Interpolation::Linear;
            else if (sampler.interpolation == "CUBICSPLINE") channel.interpolation = Interpolation::CubicSpline;
            else fail(samplerElement, "unknown interpolation \"" + sampler.interpolation + "\"");

            const std::vector<double> times = read(sampler.input, samplerElement + " input", {TINYGLTF_TYPE_SCALAR});
            if (times.empty()) fail(samplerElement, "has no keys");
            for (std::size_t k = 0; k < times.size(); ++k) {
                if (!std::isfinite(times[k])) fail(samplerElement + " input", "key " + std::to_string(k) + " has a time that is not finite");
                if (k > 0 && !(times[k] > times[k - 1])) fail(samplerElement + " input", "key times do not increase at key " + std::to_string(k));
            }
            const bool rotation = !weights && channel.target == ChannelTarget::Rotation;
            std::size_t components = rotation ? 4 : 3;
            if (weights) {
                const auto targets = morphTargetsOfJoint_.find(channel.joint);
                if (targets == morphTargetsOfJoint_.end()) fail(element, "animates the weights of node " + std::to_string(source.target_node) + ", which has no morph targets");
                components = targets->second;
            }
            const std::vector<double> values =
                read(sampler.output, samplerElement + " output", {weights ? TINYGLTF_TYPE_SCALAR : rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3});
            requireFinite(values, samplerElement + " output");
            const std::size_t perKey = channel.interpolation == Interpolation::CubicSpline ? 3 : 1;
            if (values.size() != times.size() * perKey * components)
                fail(samplerElement + " output", std::to_string(values.size() / components) + " values for " + std::to_string(times.size()) + " keys (" +
                                                     std::to_string(perKey) + " per key expected)");
            channel.firstKey = std::uint32_t(clip.times.size());
            channel.keyCount = std::uint32_t(times.size());
            for (double t : times) clip.times.push_back(float(t));
            clip.start = std::min(clip.start, float(times.front()));
            clip.end = std::max(clip.end, float(times.back()));
            if (weights) {
                clip.weightChannels.push_back({channel.joint, channel.interpolation, channel.firstKey, channel.keyCount,
                                               std::uint32_t(clip.weights.size()), std::uint32_t(components)});
                for (double w : values) clip.weights.push_back(float(w));
                continue;
            }
            channel.firstValue = std::uint32_t(clip.values.size());
            for (std::size_t i = 0; i < values.size(); i += components)
                clip.values.push_back({float(values[i]), float(values[i + 1]), float(values[i + 2]), rotation ? float(values[i + 3]) : 0.0f});
            clip.channels.push_back(channel);
        }
        if (clip.channels.empty() && clip.weightChannels.empty()) clip.start = clip.end = 0.0f;
        asset_.clips.push_back(std::move(clip));
    }

    std::string file_;
    const tinygltf::Model& model_;
    CharacterAsset asset_;
    std::vector<int> jointOfNode_;
    std::vector<int> nodeOfJoint_;
    std::vector<int> slotOfMaterial_;
    std::map<std::uint32_t, std::uint32_t> morphTargetsOfJoint_;  // morph target count of each mesh node
};

tinygltf::Model loadModel(const fs::path& file) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&keepEncodedImage, nullptr);
    tinygltf::Model model;
    std::string error, warning;
    const bool binary = lowercase(file.extension().string()) == ".glb";
    const bool loaded = binary ? loader.LoadBinaryFromFile(&model, &error, &warning, file.string())
                               : loader.LoadASCIIFromFile(&model, &error, &warning, file.string());
    if (!loaded) {
        while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
        throw engine::Error(file.string() + ": not a valid glTF 2.0 file: " + (error.empty() ? "unknown problem" : error));
    }
    return model;
}

TextureWrap wrapMode(int mode, const std::string& element) {
    switch (mode) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return TextureWrap::Repeat;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::MirroredRepeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::ClampToEdge;
    default: throw engine::Error(element + ": unknown wrap mode " + std::to_string(mode));
    }
}

// The reader for an embedded image's MIME type: glTF allows PNG and JPEG.
std::string imageFormat(const std::string& mimeType, const std::string& element) {
    if (mimeType == "image/png") return "png";
    if (mimeType == "image/jpeg") return "jpg";
    throw engine::Error(element + ": MIME type \"" + mimeType + "\" is not supported (image/png and image/jpeg are)");
}

}  // namespace

CharacterAsset importGltf(const fs::path& file) {
    const tinygltf::Model model = loadModel(file);
    return Importer(file, model).run();
}

GltfTextureImage readGltfTexture(const fs::path& file, int texture) {
    const tinygltf::Model model = loadModel(file);
    const std::string prefix = file.string() + ": ";
    try {
        const tinygltf::Image& image = textureImage(model, texture);
        const int source = model.textures[std::size_t(texture)].source;
        const std::string element = "texture " + std::to_string(texture) + " image " + std::to_string(source);
        GltfTextureImage result;
        if (const int sampler = model.textures[std::size_t(texture)].sampler; sampler >= 0) {
            const std::string samplerElement = "texture " + std::to_string(texture) + " sampler " + std::to_string(sampler);
            if (std::size_t(sampler) >= model.samplers.size()) throw engine::Error(samplerElement + ": does not exist");
            result.wrapS = wrapMode(model.samplers[std::size_t(sampler)].wrapS, samplerElement + " wrapS");
            result.wrapT = wrapMode(model.samplers[std::size_t(sampler)].wrapT, samplerElement + " wrapT");
        }
        if (image.bufferView >= 0) {
            const tinygltf::BufferView& view = model.bufferViews[std::size_t(image.bufferView)];  // tinygltf checked the index
            const tinygltf::Buffer& buffer = model.buffers[std::size_t(view.buffer)];
            if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
                throw engine::Error(element + ": buffer view " + std::to_string(image.bufferView) + " lies past the end of its buffer: truncated?");
            result.image = engine::readImageFromMemory({buffer.data.data() + view.byteOffset, view.byteLength}, imageFormat(image.mimeType, element),
                                                       prefix + element);
        } else if (image.as_is) {
            result.image = engine::readImageFromMemory(image.image, imageFormat(image.mimeType, element), prefix + element);
        } else {
            // An external file, relative to the glTF file; its errors name it.
            try {
                result.image = engine::readImage(file.parent_path() / tinygltf::dlib::urldecode(image.uri));
            } catch (const engine::Error& e) {
                throw engine::Error(element + ": " + e.what());
            }
        }
        return result;
    } catch (const engine::Error& e) {
        const std::string message = e.what();
        throw engine::Error(message.starts_with(prefix) ? message : prefix + message);
    }
}

}  // namespace character

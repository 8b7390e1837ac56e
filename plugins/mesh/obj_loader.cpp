#include "obj_loader.h"

#include <engine/document.h>
#include <engine/error.h>

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <unordered_map>

namespace meshio {

namespace {

namespace fs = std::filesystem;
using engine::Properties;
using engine::Value;

// Warnings of tinyobjloader that do not change what is loaded. Every other warning (a missing
// MTL file, a usemtl naming no material, indices out of range) means the mesh would silently
// differ from the file, so it is an error.
constexpr std::array<std::string_view, 3> kHarmlessWarnings{
    "Degenerated face found", "Both `d` and `Tr` parameters defined", "Empty group name"};

void checkWarnings(const std::string& file, const std::string& warnings) {
    std::string serious;
    std::size_t start = 0;
    while (start < warnings.size()) {
        const std::size_t end = std::min(warnings.find('\n', start), warnings.size());
        std::string_view line = std::string_view(warnings).substr(start, end - start);
        start = end + 1;
        // tinyobjloader ends some warnings with "\n." and others with "\n\n".
        if (line.empty() || line == ".") continue;
        const bool harmless = std::any_of(kHarmlessWarnings.begin(), kHarmlessWarnings.end(),
                                          [&](std::string_view h) { return line.find(h) != std::string_view::npos; });
        if (!harmless) serious += (serious.empty() ? "" : "; ") + std::string(line);
    }
    if (!serious.empty()) throw engine::Error(file + ": " + serious);
}

std::string trimmed(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
    return text;
}

// A vertex of the output mesh: one combination of the OBJ's position, normal and texcoord
// indices. Corners that get their face's flat normal are unique to that face.
struct CornerKey {
    int position;
    int normal;
    int texcoord;
    std::uint32_t flatFace;  // kShared unless the corner takes the face normal

    static constexpr std::uint32_t kShared = UINT32_MAX;
    bool operator==(const CornerKey&) const = default;
};

struct CornerKeyHash {
    std::size_t operator()(const CornerKey& key) const {
        std::size_t h = std::hash<int>()(key.position);
        for (std::size_t part : {std::size_t(std::uint32_t(key.normal)), std::size_t(std::uint32_t(key.texcoord)),
                                 std::size_t(key.flatFace)}) {
            h ^= part + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        }
        return h;
    }
};

bool nonZero(const tinyobj::real_t color[3]) { return color[0] != 0 || color[1] != 0 || color[2] != 0; }

// The engine material for an MTL material, made by whatever plugin provides the type:
//   Ke            -> "emissive"   {radiance: Ke}
//   illum 4, 6, 7 -> "dielectric" {ior: Ni}          (the glass illumination models)
//   Ks            -> "glossy"     {albedo: Kd, specular: Ks, roughness: sqrt(2 / (Ns + 2))}
//   otherwise     -> "diffuse"    {albedo: Kd}
// map_Kd replaces Kd by an image texture. The roughness is the Beckmann roughness whose
// distribution matches a Phong lobe of exponent Ns (Walter et al. 2007).
std::shared_ptr<const engine::Material> createMaterial(const tinyobj::material_t& material, const Properties& geometry,
                                                       const fs::path& folder, engine::HostServices& services) {
    const Value* fileValue = geometry.getValue("file");
    const engine::FileLoc loc = fileValue ? fileValue->loc() : geometry.loc();
    auto number = [&](double x) { return Value::makeNumber(x, loc); };
    auto color = [&](const tinyobj::real_t c[3]) {
        return Value::makeArray({number(c[0]), number(c[1]), number(c[2])}, loc);
    };
    auto albedo = [&]() {
        if (material.diffuse_texname.empty()) return color(material.diffuse);
        Value texture = Value::makeObject(loc);
        texture.set("type", Value::makeString("image", loc), loc);
        texture.set("file", Value::makeString(material.diffuse_texname, loc), loc);
        return texture;
    };

    // Texture paths in an MTL file are relative to the folder of the OBJ and MTL files.
    Properties parameters(Value::makeObject(loc), geometry.keyPath("file") + "#" + material.name, folder);
    std::string type;
    if (nonZero(material.emission)) {
        type = "emissive";
        parameters = parameters.with("radiance", color(material.emission));
    } else if (material.illum == 4 || material.illum == 6 || material.illum == 7) {
        type = "dielectric";
        parameters = parameters.with("ior", number(material.ior));
    } else if (nonZero(material.specular)) {
        type = "glossy";
        const double exponent = std::max(0.0, double(material.shininess));
        parameters = parameters.with("albedo", albedo())
                         .with("specular", color(material.specular))
                         .with("roughness", number(std::sqrt(2.0 / (exponent + 2.0))));
    } else {
        type = "diffuse";
        parameters = parameters.with("albedo", albedo());
    }
    // An unknown type (no plugin provides it) is the scene's problem and propagates.
    return services.create<engine::Material>(type, parameters);
}

}  // namespace

ObjMesh loadObj(const fs::path& file, const Properties& properties, engine::HostServices& services) {
    const std::string name = file.string();
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = file.parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(name, config) || !reader.Error().empty()) {
        throw engine::Error(name + ": " + trimmed(reader.Error().empty() ? "cannot read the file" : reader.Error()));
    }
    checkWarnings(name, reader.Warning());

    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const std::vector<tinyobj::shape_t>& shapes = reader.GetShapes();
    const std::vector<tinyobj::material_t>& materials = reader.GetMaterials();
    const std::size_t positionCount = attrib.vertices.size() / 3;
    const std::size_t normalCount = attrib.normals.size() / 3;
    const std::size_t texcoordCount = attrib.texcoords.size() / 2;

    // What the whole mesh needs: normals if any corner has one (the others get flat face
    // normals), uvs if any corner has one, material slots if any face names a material.
    bool anyNormals = false, anyUvs = false, anyDefaultMaterial = false;
    std::vector<bool> materialUsed(materials.size(), false);
    for (const tinyobj::shape_t& shape : shapes) {
        for (const tinyobj::index_t& corner : shape.mesh.indices) {
            anyNormals |= corner.normal_index >= 0;
            anyUvs |= corner.texcoord_index >= 0;
        }
        for (const int id : shape.mesh.material_ids) {
            if (id >= 0 && std::size_t(id) < materials.size()) materialUsed[std::size_t(id)] = true;
            else anyDefaultMaterial = true;
        }
    }

    ObjMesh result;
    // Slots are the used materials in MTL order, then one without a material if some faces
    // have none.
    std::vector<std::uint32_t> slotOf(materials.size(), 0);
    for (std::size_t m = 0; m < materials.size(); ++m) {
        if (!materialUsed[m]) continue;
        slotOf[m] = static_cast<std::uint32_t>(result.materials.size());
        result.materials.push_back(createMaterial(materials[m], properties, file.parent_path(), services));
        result.materialNames.push_back(materials[m].name);
    }
    const bool useSlots = !result.materials.empty();
    const auto defaultSlot = static_cast<std::uint32_t>(result.materials.size());
    if (useSlots && anyDefaultMaterial) {
        result.materials.push_back(nullptr);
        result.materialNames.emplace_back();
    }

    engine::TriangleMesh& mesh = result.mesh;
    std::unordered_map<CornerKey, std::uint32_t, CornerKeyHash> vertexOf;
    auto position = [&](int index) {
        const std::size_t i = std::size_t(index) * 3;
        return glm::vec3(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]);
    };
    std::uint32_t faceNumber = 0;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& faces = shape.mesh;
        std::size_t offset = 0;
        for (std::size_t f = 0; f < faces.num_face_vertices.size(); ++f, ++faceNumber) {
            // Numbered after triangulation, from 0, within the OBJ object or group.
            auto where = [&] { return name + ": object \"" + shape.name + "\", triangle " + std::to_string(f); };
            if (faces.num_face_vertices[f] != 3 || offset + 3 > faces.indices.size()) {
                throw engine::Error(where() + ": could not be triangulated");
            }
            const tinyobj::index_t* corners = &faces.indices[offset];
            offset += 3;
            for (int c = 0; c < 3; ++c) {
                const tinyobj::index_t& corner = corners[c];
                if (corner.vertex_index < 0 || std::size_t(corner.vertex_index) >= positionCount)
                    throw engine::Error(where() + ": refers to vertex " + std::to_string(corner.vertex_index + 1) +
                                        " of " + std::to_string(positionCount));
                if (corner.normal_index >= 0 && std::size_t(corner.normal_index) >= normalCount)
                    throw engine::Error(where() + ": refers to normal " + std::to_string(corner.normal_index + 1) +
                                        " of " + std::to_string(normalCount));
                if (corner.texcoord_index >= 0 && std::size_t(corner.texcoord_index) >= texcoordCount)
                    throw engine::Error(where() + ": refers to texture coordinate " +
                                        std::to_string(corner.texcoord_index + 1) + " of " +
                                        std::to_string(texcoordCount));
            }
            glm::vec3 faceNormal = glm::cross(position(corners[1].vertex_index) - position(corners[0].vertex_index),
                                              position(corners[2].vertex_index) - position(corners[0].vertex_index));
            const float area = glm::length(faceNormal);
            // A degenerate triangle is never hit, so any unit normal serves it.
            faceNormal = area > 0.0f && std::isfinite(area) ? faceNormal / area : glm::vec3(0.0f, 0.0f, 1.0f);

            for (int c = 0; c < 3; ++c) {
                const tinyobj::index_t& corner = corners[c];
                glm::vec3 normal = faceNormal;
                bool fileNormal = false;
                if (corner.normal_index >= 0) {
                    const std::size_t i = std::size_t(corner.normal_index) * 3;
                    const glm::vec3 n(attrib.normals[i], attrib.normals[i + 1], attrib.normals[i + 2]);
                    const float length = glm::length(n);
                    // Zero normals (some exporters write them) fall back to the face normal.
                    if (length > 0.0f && std::isfinite(length)) {
                        normal = n / length;
                        fileNormal = true;
                    }
                }
                const CornerKey key{corner.vertex_index, fileNormal ? corner.normal_index : -1, corner.texcoord_index,
                                    anyNormals && !fileNormal ? faceNumber : CornerKey::kShared};
                const auto [it, inserted] = vertexOf.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
                if (inserted) {
                    mesh.positions.push_back(position(corner.vertex_index));
                    if (anyNormals) mesh.normals.push_back(normal);
                    if (anyUvs) {
                        glm::vec2 uv(0.0f);
                        if (corner.texcoord_index >= 0) {
                            const std::size_t i = std::size_t(corner.texcoord_index) * 2;
                            uv = glm::vec2(attrib.texcoords[i], attrib.texcoords[i + 1]);
                            if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
                                throw engine::Error(where() + ": texture coordinate " +
                                                    std::to_string(corner.texcoord_index + 1) + " is not finite");
                            }
                        }
                        mesh.uvs.push_back(uv);
                    }
                }
                mesh.indices.push_back(it->second);
            }
            if (useSlots) {
                const int id = f < faces.material_ids.size() ? faces.material_ids[f] : -1;
                mesh.faceMaterials.push_back(id >= 0 && std::size_t(id) < materials.size() ? slotOf[std::size_t(id)]
                                                                                           : defaultSlot);
            }
        }
    }
    if (mesh.indices.empty()) throw engine::Error(name + ": the file has no faces");
    return result;
}

}  // namespace meshio

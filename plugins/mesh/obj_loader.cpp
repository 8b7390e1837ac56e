#include "obj_loader.h"

#include "obj_cage.h"
#include "text_file.h"

#include <engine/document.h>
#include <engine/error.h>

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace meshio {

namespace {

namespace fs = std::filesystem;
using engine::Properties;
using engine::Value;

// Warnings of tinyobjloader that do not change what is loaded, and the one for a usemtl naming
// no material, which ObjStatements reports with its line. Every other warning (indices out of
// range) means the mesh would silently differ from the file, so it is an error.
constexpr std::array<std::string_view, 4> kHarmlessWarnings{
    "Degenerated face found", "Both `d` and `Tr` parameters defined", "Empty group name", "] not found in .mtl"};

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

// The statements of an OBJ file that the loader handles itself, before tinyobjloader reads it.
struct ObjLine {
    std::size_t start, end;  // of the line's text, without its line break
    int number;
};

struct ObjStatement {
    int line;
    std::string argument;  // the rest of the line, trimmed
};

struct ObjStatements {
    std::vector<ObjLine> lines;
    std::vector<ObjStatement> mtllibs, usemtls;
    int firstPointLine = 0, firstLineLine = 0;  // of the first p and l statements (0: none)
};

std::string_view trimmedView(std::string_view text) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
    return text;
}

// The keyword of a statement line and the rest after it.
std::pair<std::string_view, std::string_view> splitStatement(std::string_view line) {
    line = trimmedView(line);
    const std::size_t space = line.find_first_of(" \t");
    if (space == std::string_view::npos) return {line, {}};
    return {line.substr(0, space), trimmedView(line.substr(space))};
}

ObjStatements scanStatements(std::string_view text) {
    ObjStatements result;
    std::size_t pos = 0;
    for (int number = 1; pos <= text.size(); ++number) {
        std::size_t end = std::min(text.find('\n', pos), text.size());
        result.lines.push_back({pos, end, number});
        const auto [keyword, rest] = splitStatement(text.substr(pos, end - pos));
        if (keyword == "mtllib") result.mtllibs.push_back({number, std::string(rest)});
        else if (keyword == "usemtl") result.usemtls.push_back({number, std::string(rest.substr(0, rest.find_first_of(" \t")))});
        else if (keyword == "p" && result.firstPointLine == 0) result.firstPointLine = number;
        else if (keyword == "l" && result.firstLineLine == 0) result.firstLineLine = number;
        pos = end + 1;
    }
    return result;
}

// A file name as written in an OBJ or MTL file, with '\' read as a path separator.
std::string withForwardSlashes(std::string name, const fs::path& file, int line, ImportReport& report) {
    if (name.find('\\') == std::string::npos) return name;
    std::replace(name.begin(), name.end(), '\\', '/');
    report.warn(file, line, "file names use '\\' as the path separator", "read as '/'");
    return name;
}

// MTL statements that name a texture file (its last word).
bool namesTexture(std::string_view keyword) {
    return keyword.starts_with("map_") || keyword == "bump" || keyword == "disp" || keyword == "decal" ||
           keyword == "refl" || keyword == "norm";
}

// The materials of every MTL file the OBJ names, read before the OBJ so that their order in
// it does not matter.
struct MaterialLibrary {
    std::vector<tinyobj::material_t> materials;
    std::map<std::string, int> indexOf;
    std::vector<std::string> files;  // as found, for messages
};

void readMtlFile(const fs::path& path, MaterialLibrary& library, ImportReport& report) {
    std::string text = decodeText(readFileBytes(path), path, report);
    // Texture paths written on Windows.
    std::string fixed;
    std::size_t pos = 0;
    for (int line = 1; pos <= text.size(); ++line) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        std::string content = text.substr(pos, end - pos);
        if (namesTexture(splitStatement(content).first)) content = withForwardSlashes(content, path, line, report);
        fixed += content;
        if (end < text.size()) fixed += '\n';
        pos = end + 1;
    }
    std::istringstream stream(fixed);
    std::string warnings, errors;
    tinyobj::LoadMtl(&library.indexOf, &library.materials, &stream, &warnings, &errors);
    if (!errors.empty()) throw engine::Error(path.string() + ": " + trimmed(errors));
    library.files.push_back(path.filename().string());
}

// Whether `path` names a file (or, for exists, anything): false, not an exception, for a name the
// system refuses (too long, say), which is then "not found" like any other.
bool objPathExists(const fs::path& path) {
    std::error_code error;
    return fs::exists(path, error);
}
bool objIsFile(const fs::path& path) {
    std::error_code error;
    return fs::is_regular_file(path, error);
}

// Reads the MTL files of every mtllib statement, wherever it is. A file that is not where the
// statement says is looked for beside the OBJ file (exporters write absolute paths of the
// machine they ran on); one that is not there either leaves its materials to the default.
MaterialLibrary readMaterialLibraries(const fs::path& file, const ObjStatements& statements, ImportReport& report) {
    MaterialLibrary library;
    const fs::path folder = file.parent_path();
    for (const ObjStatement& mtllib : statements.mtllibs) {
        const std::string argument = withForwardSlashes(mtllib.argument, file, mtllib.line, report);
        // One name with spaces, or several names.
        std::vector<std::string> names{argument};
        if (!objPathExists(folder / argument)) {
            names.clear();
            std::istringstream words(argument);
            for (std::string word; words >> word;) names.push_back(word);
        }
        for (const std::string& name : names) {
            fs::path path = folder / name;
            if (!objIsFile(path)) {
                const fs::path beside = folder / fs::path(name).filename();
                if (objIsFile(beside)) {
                    report.warn(file, mtllib.line, "mtllib \"" + name + "\" is not there",
                                "read " + beside.filename().string() + " beside the OBJ file");
                    path = beside;
                } else {
                    report.warn(file, mtllib.line, "mtllib \"" + name + "\": the file is not found",
                                "faces using its materials get the default material");
                    continue;
                }
            }
            readMtlFile(path, library, report);
        }
    }
    return library;
}

// Hands tinyobjloader the materials read beforehand, at the one mtllib statement it is shown.
class PreloadedMaterials final : public tinyobj::MaterialReader {
public:
    explicit PreloadedMaterials(const MaterialLibrary& library) : library_(library) {}

    bool operator()(const std::string&, std::vector<tinyobj::material_t>* materials, std::map<std::string, int>* indexOf,
                    std::string*, std::string*) override {
        *materials = library_.materials;
        *indexOf = library_.indexOf;
        return true;
    }

private:
    const MaterialLibrary& library_;
};

// The OBJ text as tinyobjloader reads it: the mtllib statements blanked (line numbers stay)
// but for one, placed before the first usemtl, that gets the preloaded materials.
std::string textForTinyObj(std::string_view text, const ObjStatements& statements, const fs::path& file,
                           ImportReport& report) {
    std::string out(text);
    for (const ObjStatement& mtllib : statements.mtllibs) {
        const ObjLine& line = statements.lines[std::size_t(mtllib.line - 1)];
        std::fill(out.begin() + std::ptrdiff_t(line.start), out.begin() + std::ptrdiff_t(line.end), ' ');
    }
    if (statements.mtllibs.empty()) return out;
    constexpr std::string_view kAnchor = "mtllib preloaded";
    const int firstUse = statements.usemtls.empty() ? INT32_MAX : statements.usemtls.front().line;
    const ObjStatement& first = statements.mtllibs.front();
    int anchor = first.line;
    if (first.line > firstUse) {
        report.warn(file, first.line, "mtllib comes after the first usemtl (line " + std::to_string(firstUse) + ")",
                    "its materials apply to the whole file");
        // A line before the first usemtl that means nothing to the mesh: a blank line, a
        // comment, or an object, group or smoothing statement (all groups are merged).
        anchor = 0;
        for (int number = firstUse - 1; number >= 1 && anchor == 0; --number) {
            const ObjLine& line = statements.lines[std::size_t(number - 1)];
            const std::string_view keyword = splitStatement(text.substr(line.start, line.end - line.start)).first;
            if (keyword.empty() || keyword.starts_with('#') || keyword == "o" || keyword == "g" || keyword == "s")
                anchor = number;
        }
        // Nothing to replace: the statement goes before the first line, and tinyobjloader's
        // own messages (bad indices) then count one line too many.
        if (anchor == 0) return std::string(kAnchor) + "\n" + out;
    }
    const ObjLine& line = statements.lines[std::size_t(anchor - 1)];
    if (line.end - line.start >= kAnchor.size()) {
        std::fill(out.begin() + std::ptrdiff_t(line.start), out.begin() + std::ptrdiff_t(line.end), ' ');
        out.replace(line.start, kAnchor.size(), kAnchor);
    } else {
        out.replace(line.start, line.end - line.start, kAnchor);
    }
    return out;
}

// sRGB colour components (OBJ vertex colours, 0..1) to linear.
glm::vec3 linearFromSrgb(glm::vec3 c) {
    for (int i = 0; i < 3; ++i) {
        const float x = std::clamp(c[i], 0.0f, 1.0f);
        c[i] = x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
    }
    return c;
}

bool nonZero(const tinyobj::real_t color[3]) { return color[0] != 0 || color[1] != 0 || color[2] != 0; }

// The engine material for an MTL material, made by whatever plugin provides the type:
//   Ke            -> "emissive"   {radiance: Ke}
//   illum 4, 6, 7 -> "dielectric" {ior: Ni}          (the glass illumination models)
//   Ks            -> "glossy"     {albedo: Kd, specular: Ks, roughness: sqrt(2 / (Ns + 2))}
//   otherwise     -> "diffuse"    {albedo: Kd}
// map_Kd replaces Kd by an image texture. The roughness is the Beckmann roughness whose
// distribution matches a Phong lobe of exponent Ns (Walter et al. 2007).
std::shared_ptr<const engine::Material> createMaterial(const tinyobj::material_t& material, const Properties& geometry,
                                                       const fs::path& file, engine::HostServices& services,
                                                       ImportReport& report) {
    const fs::path folder = file.parent_path();
    std::string textureFile = material.diffuse_texname;
    if (!textureFile.empty() && !objIsFile(folder / textureFile)) {
        report.warn(file, 0, "material \"" + material.name + "\": texture \"" + textureFile + "\" is not found",
                    "its Kd colour is used");
        textureFile.clear();
    }
    const Value* fileValue = geometry.getValue("file");
    const engine::FileLoc loc = fileValue ? fileValue->loc() : geometry.loc();
    auto number = [&](double x) { return Value::makeNumber(x, loc); };
    auto color = [&](const tinyobj::real_t c[3]) {
        return Value::makeArray({number(c[0]), number(c[1]), number(c[2])}, loc);
    };
    auto albedo = [&]() {
        if (textureFile.empty()) return color(material.diffuse);
        Value texture = Value::makeObject(loc);
        texture.set("type", Value::makeString("image", loc), loc);
        texture.set("file", Value::makeString(textureFile, loc), loc);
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

// Points (p) and lines (l) beside faces are skipped: the faces are the mesh. A file without
// faces is a point cloud: its p statements' vertices, else all its vertices.
void keepPointsAndLinesApart(const fs::path& file, const ObjStatements& statements, const tinyobj::attrib_t& attrib,
                             const std::vector<tinyobj::shape_t>& shapes, ImportedMesh& result, ImportReport& report) {
    std::size_t lineCount = 0;
    std::vector<int> pointVertices;
    for (const tinyobj::shape_t& shape : shapes) {
        lineCount += shape.lines.num_line_vertices.size();
        for (const tinyobj::index_t& point : shape.points.indices) pointVertices.push_back(point.vertex_index);
    }
    const bool hasFaces = !result.mesh.indices.empty() || !result.cage.faceSizes.empty();
    if (lineCount > 0) {
        report.warn(file, statements.firstLineLine, std::to_string(lineCount) + " line statements (l)",
                    "skipped: lines are not rendered");
    }
    if (hasFaces) {
        if (!pointVertices.empty()) {
            report.warn(file, statements.firstPointLine,
                        std::to_string(pointVertices.size()) + " points (p) beside the faces",
                        "skipped: the faces are the mesh");
        }
        return;
    }
    const std::size_t vertexCount = attrib.vertices.size() / 3;
    if (vertexCount == 0 || (lineCount > 0 && pointVertices.empty()))
        throw engine::Error(file.string() + ": the file has no faces" + (lineCount > 0 ? " (only lines)" : ""));
    if (pointVertices.empty()) {
        pointVertices.resize(vertexCount);
        for (std::size_t v = 0; v < vertexCount; ++v) pointVertices[v] = int(v);
    }
    const bool colored = attrib.colors.size() == attrib.vertices.size();
    PointCloud& points = result.points;
    for (const int v : pointVertices) {
        if (v < 0 || std::size_t(v) >= vertexCount)
            throw engine::Error(file.string() + ": a point refers to vertex " + std::to_string(v + 1) + " of " +
                                std::to_string(vertexCount));
        const std::size_t i = std::size_t(v) * 3;
        points.positions.emplace_back(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]);
        if (colored)
            points.colors.push_back(linearFromSrgb({attrib.colors[i], attrib.colors[i + 1], attrib.colors[i + 2]}));
    }
}

}  // namespace

ImportedMesh loadObj(const fs::path& file, const Properties& properties, engine::HostServices& services,
                     ImportReport& report, bool keepPolygons) {
    const std::string name = file.string();
    const std::string text = decodeText(readFileBytes(file), file, report);
    const ObjStatements statements = scanStatements(text);
    const MaterialLibrary library = readMaterialLibraries(file, statements, report);
    for (const ObjStatement& use : statements.usemtls) {
        if (use.argument.empty() || library.indexOf.count(use.argument)) continue;
        std::string files;
        for (const std::string& f : library.files) files += (files.empty() ? "" : ", ") + f;
        report.warn(file, use.line,
                    "usemtl \"" + use.argument + "\": " +
                        (files.empty() ? "the file reads no material library" : "no material of that name in " + files),
                    "its faces get the default material");
    }

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warnings, errors;
    std::istringstream stream(textForTinyObj(text, statements, file, report));
    PreloadedMaterials reader(library);
    const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warnings, &errors, &stream, &reader,
                                     /*triangulate=*/!keepPolygons, /*default_vcols_fallback=*/false);
    if (!ok || !errors.empty()) throw engine::Error(name + ": " + trimmed(errors.empty() ? "cannot read the file" : errors));
    checkWarnings(name, warnings);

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

    ImportedMesh result;
    // Slots are the used materials in MTL order, then one without a material if some faces
    // have none.
    std::vector<std::uint32_t> slotOf(materials.size(), 0);
    for (std::size_t m = 0; m < materials.size(); ++m) {
        if (!materialUsed[m]) continue;
        slotOf[m] = static_cast<std::uint32_t>(result.materials.size());
        result.materials.push_back(createMaterial(materials[m], properties, file, services, report));
        result.materialNames.push_back(materials[m].name);
    }
    const bool useSlots = !result.materials.empty();
    const auto defaultSlot = static_cast<std::uint32_t>(result.materials.size());
    if (useSlots && anyDefaultMaterial) {
        result.materials.push_back(nullptr);
        result.materialNames.emplace_back();
    }
    if (keepPolygons) {
        result.cage = objCage(file, text, attrib, shapes, useSlots ? std::span<const std::uint32_t>(slotOf) : std::span<const std::uint32_t>(),
                              defaultSlot, report);
        keepPointsAndLinesApart(file, statements, attrib, shapes, result, report);
        return result;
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
    keepPointsAndLinesApart(file, statements, attrib, shapes, result, report);
    return result;
}

}  // namespace meshio

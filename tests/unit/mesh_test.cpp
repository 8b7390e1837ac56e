// The "mesh" plugin, loaded from build/plugins: OBJ/MTL and PLY files written by the tests into
// a temporary folder, the materials an MTL file asks for (made by fake material types
// registered here), and the errors malformed files give.

#include "plugin_test_support.h"

#include <engine/material.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using engine::Category;
using engine::Properties;
using engine::TriangleMesh;

// What an MTL material turned into: the type and the parameters the mesh plugin passed.
class FakeMaterial final : public engine::Material {
public:
    std::string type;
    glm::vec3 albedoColor{-1.0f};
    std::string albedoTextureType;
    fs::path albedoTextureFile;
    glm::vec3 specular{-1.0f};
    glm::vec3 radiance{-1.0f};
    float roughness = -1.0f;
    float ior = -1.0f;
    std::string keyPath;

    glm::vec3 eval(const engine::SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return {}; }
    float pdf(const engine::SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }
    std::optional<engine::BsdfSample> sample(const engine::SurfaceInteraction&, const glm::vec3&, glm::vec2,
                                             float) const override {
        return std::nullopt;
    }
    glm::vec3 albedo(const engine::SurfaceInteraction&) const override { return albedoColor; }
};

void readAlbedo(const Properties& p, FakeMaterial& m) {
    const engine::Value* albedo = p.getValue("albedo");
    ASSERT_NE(albedo, nullptr) << "no albedo for " << m.type;
    if (albedo->isObject()) {
        const Properties texture = p.getObject("albedo");
        m.albedoTextureType = texture.getRequired<std::string>("type");
        m.albedoTextureFile = texture.getPath("file");  // must exist beside the MTL file
    } else {
        m.albedoColor = p.getColor("albedo", glm::vec3(-1.0f));
    }
}

// Registers fake "diffuse", "glossy", "emissive" and "dielectric" materials, except `missing`.
void addFakeMaterials(engine::Registry& registry, int& created, const std::string& missing = {}) {
    auto add = [&](const std::string& type, void (*read)(const Properties&, FakeMaterial&)) {
        if (type == missing) return;
        registry.add({Category::Material, type, "fake for mesh_test", "<test>",
                      [type, read, &created](const Properties& p, engine::HostServices&) {
                          auto m = std::make_shared<FakeMaterial>();
                          m->type = type;
                          m->keyPath = p.keyPath();
                          read(p, *m);
                          ++created;
                          return m;
                      }});
    };
    add("diffuse", [](const Properties& p, FakeMaterial& m) { readAlbedo(p, m); });
    add("glossy", [](const Properties& p, FakeMaterial& m) {
        readAlbedo(p, m);
        m.specular = p.getColor("specular", glm::vec3(-1.0f));
        m.roughness = p.getRequired<float>("roughness");
    });
    add("emissive", [](const Properties& p, FakeMaterial& m) { m.radiance = p.getColor("radiance", glm::vec3(-1.0f)); });
    add("dielectric", [](const Properties& p, FakeMaterial& m) { m.ior = p.getRequired<float>("ior"); });
}

class MeshPlugin : public plugintest::PluginTest {
protected:
    MeshPlugin() : PluginTest("mesh") {}

    void SetUp() override {
        PluginTest::SetUp();
        const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
        folder_ = fs::temp_directory_path() / ("engine_mesh_test_" + std::to_string(getpid()) + "_" + test->name());
        fs::remove_all(folder_);
        fs::create_directories(folder_);
        addFakeMaterials(registry_, materialsCreated_);
    }
    void TearDown() override { fs::remove_all(folder_); }

    fs::path write(const std::string& name, const std::string& content) {
        const fs::path path = folder_ / name;
        std::ofstream(path, std::ios::binary) << content;
        return path;
    }
    std::string json(const std::string& file) { return R"({"type": "mesh", "file": ")" + file + R"("})"; }

    std::shared_ptr<const engine::Shape> load(const std::string& file) { return shape(json(file), folder_); }
    TriangleMesh meshOf(const std::string& file) {
        const auto s = load(file);
        if (!s || !s->triangles()) {
            ADD_FAILURE() << "no triangles from " << file;
            return {};
        }
        return *s->triangles();
    }
    // The message of the error that loading `file` gives, which must be located at "file".
    std::string loadError(const std::string& file) {
        const engine::Diagnostic d = creationError(json(file), folder_);
        EXPECT_EQ(d.keyPath, "geometry.file") << d.message;
        EXPECT_EQ(d.loc.toString(), "test.json:1:26") << d.message;
        return d.message;
    }

    fs::path folder_;
    int materialsCreated_ = 0;
};

// Evaluates `haystack` once: it is often a call that loads a file.
#define EXPECT_CONTAINS(haystack, needle)                                              \
    do {                                                                               \
        const std::string text_ = (haystack);                                          \
        EXPECT_NE(text_.find(needle), std::string::npos) << "in: " << text_;           \
    } while (false)

const FakeMaterial* fake(const std::shared_ptr<const engine::Material>& material) {
    return dynamic_cast<const FakeMaterial*>(material.get());
}

const char* kCubeObj = R"(# a unit cube of quads, no normals or uvs
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)";

}  // namespace

TEST_F(MeshPlugin, RegistersMeshType) {
    ASSERT_NE(registry_.find(Category::Geometry, "mesh"), nullptr);
    EXPECT_EQ(host_.libraries().at(0).name, "mesh");
}

TEST_F(MeshPlugin, ObjQuadsAreTriangulatedAndFlatWithoutNormals) {
    write("cube.obj", kCubeObj);
    const TriangleMesh mesh = meshOf("cube.obj");
    EXPECT_EQ(mesh.triangleCount(), 12u);
    EXPECT_EQ(mesh.positions.size(), 8u) << "corners sharing a position share a vertex";
    EXPECT_TRUE(mesh.normals.empty());
    EXPECT_TRUE(mesh.uvs.empty());
    EXPECT_TRUE(mesh.faceMaterials.empty());
    EXPECT_EQ(mesh.bounds().lower, glm::vec3(0.0f));
    EXPECT_EQ(mesh.bounds().upper, glm::vec3(1.0f));
    // Counter-clockwise from outside, as in the file.
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                        c = mesh.positions[mesh.indices[3 * t + 2]];
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - glm::vec3(0.5f)), 0.0f) << "triangle " << t;
    }
    EXPECT_TRUE(load("cube.obj")->materials.empty());
}

TEST_F(MeshPlugin, ObjNormalsAndUvsPerCorner) {
    write("quad.obj", R"(v 0 0 0
v 2 0 0
v 2 2 0
v 0 2 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 3
f 1/1/1 2/2/1 3/3/1 4/4/1
)");
    const TriangleMesh mesh = meshOf("quad.obj");
    ASSERT_EQ(mesh.triangleCount(), 2u);
    ASSERT_EQ(mesh.positions.size(), 4u);
    ASSERT_EQ(mesh.normals.size(), 4u);
    ASSERT_EQ(mesh.uvs.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(mesh.normals[i], glm::vec3(0, 0, 1)) << "normalised";
        EXPECT_EQ(mesh.uvs[i], glm::vec2(mesh.positions[i]) / 2.0f) << "vertex " << i;
    }
}

TEST_F(MeshPlugin, ObjFacesWithoutNormalsGetFlatNormalsInAMeshWithNormals) {
    // Two triangles share an edge; only the first has (bent) normals.
    write("mixed.obj", R"(v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 1
vn 0 1 1
f 1//1 2//1 3//1
f 2 4 3
)");
    const TriangleMesh mesh = meshOf("mixed.obj");
    ASSERT_EQ(mesh.triangleCount(), 2u);
    ASSERT_EQ(mesh.normals.size(), 6u) << "the shared edge is split: the faces' normals differ";
    const glm::vec3 bent = glm::normalize(glm::vec3(0, 1, 1));
    const glm::vec3 flat = glm::normalize(glm::cross(glm::vec3(1, 1, 1) - glm::vec3(1, 0, 0), glm::vec3(0, 1, 0) - glm::vec3(1, 0, 0)));
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(glm::distance(mesh.normals[mesh.indices[std::size_t(c)]], bent), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::distance(mesh.normals[mesh.indices[3 + std::size_t(c)]], flat), 0.0f, 1e-6f);
    }
}

TEST_F(MeshPlugin, MtlMaterialsBecomeEngineMaterialsPerSlot) {
    write("wood.png", "not really an image: the fake material only checks that it exists");
    write("scene.mtl", R"(newmtl red
Kd 0.8 0.1 0.1

newmtl shiny
Kd 0.2 0.3 0.4
Ks 0.5 0.5 0.5
Ns 98

newmtl lamp
Kd 0 0 0
Ke 4 3 2

newmtl glass
Kd 1 1 1
Ks 1 1 1
Ni 1.45
illum 7

newmtl wood
Kd 1 1 1
map_Kd wood.png

newmtl unused
Kd 0.5 0.5 0.5
)");
    write("scene.obj", R"(mtllib scene.mtl
v 0 0 0
v 1 0 0
v 0 1 0
f 1 2 3
usemtl wood
f 1 2 3
usemtl red
f 1 2 3
f 1 2 3
usemtl glass
f 1 2 3
usemtl lamp
f 1 2 3
usemtl shiny
f 1 2 3
)");
    const auto s = load("scene.obj");
    ASSERT_NE(s, nullptr);
    // Slots: the used materials in MTL order, then one for the face without a material.
    EXPECT_EQ(s->materialNames, (std::vector<std::string>{"red", "shiny", "lamp", "glass", "wood", ""}));
    EXPECT_EQ(s->triangles()->faceMaterials, (std::vector<std::uint32_t>{5, 4, 0, 0, 3, 2, 1}));
    EXPECT_EQ(materialsCreated_, 5) << "the unused material is not created";
    ASSERT_EQ(s->materials.size(), 6u);
    EXPECT_EQ(s->materials[5], nullptr);

    const FakeMaterial* red = fake(s->materials[0]);
    ASSERT_NE(red, nullptr);
    EXPECT_EQ(red->type, "diffuse");
    EXPECT_EQ(red->albedoColor, glm::vec3(0.8f, 0.1f, 0.1f));
    EXPECT_EQ(red->keyPath, "geometry.file#red");

    const FakeMaterial* shiny = fake(s->materials[1]);
    EXPECT_EQ(shiny->type, "glossy");
    EXPECT_EQ(shiny->albedoColor, glm::vec3(0.2f, 0.3f, 0.4f));
    EXPECT_EQ(shiny->specular, glm::vec3(0.5f));
    EXPECT_FLOAT_EQ(shiny->roughness, std::sqrt(2.0f / 100.0f));

    const FakeMaterial* lamp = fake(s->materials[2]);
    EXPECT_EQ(lamp->type, "emissive");
    EXPECT_EQ(lamp->radiance, glm::vec3(4, 3, 2));

    const FakeMaterial* glass = fake(s->materials[3]);
    EXPECT_EQ(glass->type, "dielectric");
    EXPECT_FLOAT_EQ(glass->ior, 1.45f);

    const FakeMaterial* wood = fake(s->materials[4]);
    EXPECT_EQ(wood->type, "diffuse");
    EXPECT_EQ(wood->albedoTextureType, "image");
    EXPECT_EQ(wood->albedoTextureFile, (folder_ / "wood.png").lexically_normal());
}

TEST_F(MeshPlugin, ObjWithoutMaterialsHasNoSlots) {
    write("plain.mtl", "newmtl grey\nKd 0.5 0.5 0.5\n");
    write("plain.obj", "mtllib plain.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const auto s = load("plain.obj");
    EXPECT_TRUE(s->materials.empty());
    EXPECT_TRUE(s->triangles()->faceMaterials.empty());
    EXPECT_EQ(materialsCreated_, 0);
}

TEST_F(MeshPlugin, MaterialTypeNobodyProvidesIsAnError) {
    engine::Registry registry;
    engine::PluginHost host(registry);
    ASSERT_TRUE(host.load(fs::path(ENGINE_PLUGIN_DIR) / "mesh.so").ok());
    int created = 0;
    addFakeMaterials(registry, created, "glossy");
    plugintest::TestServices services(registry);
    write("m.mtl", "newmtl shiny\nKd 0.5 0.5 0.5\nKs 1 1 1\nNs 10\n");
    write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n");
    try {
        registry.create(Category::Geometry, plugintest::parseProperties(json("m.obj"), folder_), services);
        FAIL() << "expected a SceneError";
    } catch (const engine::SceneError& e) {
        ASSERT_EQ(e.diagnostics().size(), 1u);
        EXPECT_CONTAINS(e.diagnostics()[0].message, "unknown material type \"glossy\"");
        EXPECT_EQ(e.diagnostics()[0].loc.toString(), "test.json:1:26");
    }
}

TEST_F(MeshPlugin, MtlTextureThatDoesNotExistIsAnError) {
    write("t.mtl", "newmtl wood\nmap_Kd missing.png\n");
    write("t.obj", "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl wood\nf 1 2 3\n");
    const engine::Diagnostic d = creationError(json("t.obj"), folder_);
    EXPECT_EQ(d.keyPath, "geometry.file#wood.albedo.file");
    EXPECT_CONTAINS(d.message, "missing.png");
}

TEST_F(MeshPlugin, ObjProblemsAreErrorsAtTheFileKey) {
    write("nomtl.obj", "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    std::string message = loadError("nomtl.obj");
    EXPECT_CONTAINS(message, (folder_ / "nomtl.obj").string() + ": ");
    EXPECT_CONTAINS(message, "absent.mtl");

    write("known.mtl", "newmtl red\nKd 1 0 0\n");
    write("unknown.obj", "mtllib known.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl blue\nf 1 2 3\n");
    EXPECT_CONTAINS(loadError("unknown.obj"), "blue");

    write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    EXPECT_CONTAINS(loadError("range.obj"), (folder_ / "range.obj").string() + ": ");

    write("normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n");
    EXPECT_CONTAINS(loadError("normal.obj"), "normal");

    write("empty.obj", "# nothing\nv 0 0 0\n");
    EXPECT_CONTAINS(loadError("empty.obj"), "no faces");
}

TEST_F(MeshPlugin, FileMustExistAndHaveAKnownExtension) {
    write("model.stl", "solid nothing\n");
    const std::string message = loadError("model.stl");
    EXPECT_CONTAINS(message, "unsupported mesh format \".stl\"");
    EXPECT_CONTAINS(message, ".obj, .ply");
    EXPECT_CONTAINS(loadError("absent.obj"), "file not found");

    write("CUBE.OBJ", kCubeObj);
    EXPECT_EQ(meshOf("CUBE.OBJ").triangleCount(), 12u) << "extensions are case-insensitive";
}

// ---------------------------------------------------------------------------------------
// PLY

namespace {

// A small mesh in every PLY encoding: 5 vertices with normals and uvs, a quad and a triangle.
struct PlyVertex {
    float x, y, z, nx, ny, nz, u, v;
};
const std::vector<PlyVertex> kPlyVertices = {
    {0, 0, 0, 0, 0, 2, 0, 0}, {1, 0, 0, 0, 0, 1, 1, 0}, {1, 1, 0, 0, 0, 1, 1, 1},
    {0, 1, 0, 0, 0, 1, 0, 1}, {0.5f, 2, 0.25f, 0, 0, 1, 0.5f, 2},
};
const std::vector<std::vector<int>> kPlyFaces = {{0, 1, 2, 3}, {3, 2, 4}};

std::string plyHeader(const std::string& format, const std::string& indexList = "list uchar int vertex_indices") {
    return "ply\nformat " + format + " 1.0\ncomment written by mesh_test\nelement vertex 5\n"
           "property float x\nproperty float y\nproperty float z\n"
           "property float nx\nproperty float ny\nproperty float nz\n"
           "property uchar red\n"  // skipped
           "property float u\nproperty float v\n"
           "element face 2\nproperty " + indexList + "\nproperty int flags\n"  // skipped
           "element edge 1\nproperty int vertex1\nproperty int vertex2\n"        // skipped
           "end_header\n";
}

std::string asciiPly() {
    std::string text = plyHeader("ascii");
    for (const PlyVertex& v : kPlyVertices) {
        text += std::to_string(v.x) + " " + std::to_string(v.y) + " " + std::to_string(v.z) + " " +
                std::to_string(v.nx) + " " + std::to_string(v.ny) + " " + std::to_string(v.nz) + " 255 " +
                std::to_string(v.u) + " " + std::to_string(v.v) + "\n";
    }
    for (const std::vector<int>& face : kPlyFaces) {
        text += std::to_string(face.size());
        for (int i : face) text += " " + std::to_string(i);
        text += " 7\n";
    }
    return text + "0 1\n";
}

template <class T>
void append(std::string& out, T value, bool bigEndian) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
}

std::string binaryPly(bool bigEndian) {
    std::string out = plyHeader(bigEndian ? "binary_big_endian" : "binary_little_endian");
    for (const PlyVertex& v : kPlyVertices) {
        for (float f : {v.x, v.y, v.z, v.nx, v.ny, v.nz}) append(out, f, bigEndian);
        append<std::uint8_t>(out, 255, bigEndian);
        append(out, v.u, bigEndian);
        append(out, v.v, bigEndian);
    }
    for (const std::vector<int>& face : kPlyFaces) {
        append<std::uint8_t>(out, std::uint8_t(face.size()), bigEndian);
        for (int i : face) append<std::int32_t>(out, i, bigEndian);
        append<std::int32_t>(out, 7, bigEndian);
    }
    append<std::int32_t>(out, 0, bigEndian);
    append<std::int32_t>(out, 1, bigEndian);
    return out;
}

void expectPlyMesh(const TriangleMesh& mesh) {
    ASSERT_EQ(mesh.positions.size(), 5u);
    ASSERT_EQ(mesh.normals.size(), 5u);
    ASSERT_EQ(mesh.uvs.size(), 5u);
    // The quad is fanned around its first corner, keeping the winding.
    EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 3, 2, 4}));
    for (std::size_t i = 0; i < 5; ++i) {
        const PlyVertex& v = kPlyVertices[i];
        EXPECT_EQ(mesh.positions[i], glm::vec3(v.x, v.y, v.z)) << "vertex " << i;
        EXPECT_EQ(mesh.normals[i], glm::vec3(0, 0, 1)) << "vertex " << i << " (normalised)";
        EXPECT_EQ(mesh.uvs[i], glm::vec2(v.u, v.v)) << "vertex " << i;
    }
}

}  // namespace

TEST_F(MeshPlugin, PlyAsciiAndBinaryGiveTheSameMesh) {
    write("ascii.ply", asciiPly());
    write("little.ply", binaryPly(false));
    write("big.ply", binaryPly(true));
    for (const char* file : {"ascii.ply", "little.ply", "big.ply"}) {
        SCOPED_TRACE(file);
        expectPlyMesh(meshOf(file));
    }
}

TEST_F(MeshPlugin, PlyAcceptsOtherNamesAndTypes) {
    // s/t texture coordinates, double positions, "vertex_index" with uint counts and ushort
    // indices, CRLF line ends, no normals.
    std::string text = "ply\r\nformat binary_little_endian 1.0\r\nobj_info from a scanner\r\n"
                       "element vertex 3\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
                       "property float s\r\nproperty float t\r\n"
                       "element face 1\r\nproperty list uint ushort vertex_index\r\nend_header\r\n";
    const double positions[3][3] = {{0, 0, 0}, {4, 0, 0}, {0, 4, 1e-3}};
    for (int i = 0; i < 3; ++i) {
        for (double p : positions[i]) append(text, p, false);
        append(text, 0.25f * float(i), false);
        append(text, 0.5f, false);
    }
    append<std::uint32_t>(text, 3, false);
    for (std::uint16_t i : {0, 1, 2}) append(text, i, false);
    write("names.ply", text);
    const TriangleMesh mesh = meshOf("names.ply");
    EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(mesh.positions[2], glm::vec3(0, 4, 1e-3f));
    EXPECT_EQ(mesh.uvs[1], glm::vec2(0.25f, 0.5f));
    EXPECT_TRUE(mesh.normals.empty());

    write("texture_uv.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nproperty float texture_u\nproperty float texture_v\n"
                            "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 +1\n3 0 1 2\n");
    EXPECT_EQ(meshOf("texture_uv.ply").uvs[2], glm::vec2(0, 1));
}

TEST_F(MeshPlugin, PlyZeroNormalsFallBackToFlatShading) {
    write("zero.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0 0 0 1\n1 0 0 0 0 0\n0 1 0 0 0 1\n3 0 1 2\n");
    EXPECT_TRUE(meshOf("zero.ply").normals.empty());
}

TEST_F(MeshPlugin, MalformedPlyHeadersNameTheLine) {
    const std::string vertexHeader = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string faceHeader = "element face 1\nproperty list uchar int vertex_indices\n";
    const std::string data = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    struct Case {
        std::string content, expected;
    };
    const std::vector<Case> cases = {
        {"", "line 1: the file is empty"},
        {"PLY\nformat ascii 1.0\n", "line 1: not a PLY file: the first line must be \"ply\""},
        {"ply\nformat utf8 1.0\nend_header\n", "line 2: unknown format \"utf8\""},
        {"ply\nformat ascii 2.0\nend_header\n", "line 2: unsupported PLY version \"2.0\"; expected 1.0"},
        {"ply\nelement vertex 3\n", "line 2: element before the format line"},
        {"ply\nformat ascii 1.0\nelement vertex three\n", "line 3: the count of element \"vertex\" is not a whole number: \"three\""},
        {"ply\nformat ascii 1.0\nelement vertex -3\n", "line 3: the count of element \"vertex\" is not a whole number"},
        {"ply\nformat ascii 1.0\nelement vertex 268435457\n", "line 3: element \"vertex\" has 268435457 items; at most 268435456 are supported"},
        {"ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\n", "line 3: element \"vertex\" has 99999999999999999999999 items"},
        {"ply\nformat ascii 1.0\nproperty float x\n", "line 3: property before any element"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\n", "line 4: unknown type \"float128\""},
        {"ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\n", "line 4: a list count must have an integer type"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float x\n", "line 5: property \"x\" is declared twice"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nelement vertex 3\n", "line 4: element \"vertex\" is declared twice"},
        {"ply\nformat ascii 1.0\nmaterial shiny\n", "line 3: unknown header keyword \"material\""},
        {"ply\nformat ascii 1.0\n" + vertexHeader + faceHeader, "line 8: the header has no end_header line"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" + faceHeader + "end_header\n" + data,
         "line 3: element \"vertex\" has no property \"z\""},
        {"ply\nformat ascii 1.0\n" + vertexHeader + "element face 1\nproperty list uchar float vertex_indices\nend_header\n" + data,
         "line 7: face property \"vertex_indices\" must have an integer item type, not \"float\""},
        {"ply\nformat ascii 1.0\n" + vertexHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n",
         "the file has no element \"face\" (point clouds are not meshes)"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const std::string name = "header" + std::to_string(i) + ".ply";
        write(name, cases[i].content);
        EXPECT_CONTAINS(loadError(name), (folder_ / name).string() + ": " + cases[i].expected);
    }
}

TEST_F(MeshPlugin, MalformedPlyDataNamesLineOrByteAndItem) {
    const std::string header = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
    struct Case {
        std::string content, expected;
    };
    const std::vector<Case> cases = {
        {header + "0 0 0\n1 0 0\n1 1 abc\n0 1 0\n3 0 1 2\n3 0 2 3\n", "line 12: vertex 2: expected a number, got \"abc\""},
        {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 7\n", "line 15: face 1: refers to vertex 7, but there are 4 vertices"},
        {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n2 0 2\n", "line 15: face 1: a face needs at least 3 vertices, this one has 2"},
        {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 1.5 2\n", "line 15: face 1: \"1.5\" is not a valid int"},
        {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n300 0 1 2\n3 0 2 3\n", "line 14: face 0: \"300\" is not a valid uchar"},
        {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2\n", "line 16: face 1: the file ends inside the data"},
        {header + "0 0 0\n1 0 0\n1 1 1e39\n0 1 0\n3 0 1 2\n3 0 2 3\n", "line 12: vertex 2: coordinate 1e+39 is not a finite float"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const std::string name = "data" + std::to_string(i) + ".ply";
        write(name, cases[i].content);
        EXPECT_CONTAINS(loadError(name), (folder_ / name).string() + ": " + cases[i].expected);
    }

    // Binary: a list running past the end of the file.
    std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const std::size_t dataStart = binary.size();
    for (int i = 0; i < 9; ++i) append(binary, float(i % 2), false);
    append<std::uint8_t>(binary, 200, false);
    append<std::int32_t>(binary, 0, false);
    write("short.ply", binary);
    EXPECT_CONTAINS(loadError("short.ply"), (folder_ / "short.ply").string() + ": byte " +
                                               std::to_string(dataStart + 9 * 4 + 1 + 4) +
                                               ": face 0: the file ends inside the data");
}

TEST_F(MeshPlugin, PlyCountsLargerThanTheFileAreRefusedBeforeReading) {
    // 100 million vertices cannot fit in a few bytes: refused from the header alone.
    write("huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n0123456789");
    EXPECT_CONTAINS(loadError("huge.ply"),
                    (folder_ / "huge.ply").string() + ": line 3: element \"vertex\" declares 100000000 items, which "
                                                      "need at least 1200000000 bytes");
    // In ascii every value takes at least two bytes.
    write("huge_ascii.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1000\nproperty list uchar int vertex_indices\n"
                            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_CONTAINS(loadError("huge_ascii.ply"), "line 7: element \"face\" declares 1000 items");
}

TEST_F(MeshPlugin, TruncatedPlyFilesAreErrorsNotCrashes) {
    // Every prefix of a valid file: the reader must refuse all but the complete one cleanly.
    for (const std::string& full : {asciiPly(), binaryPly(false), binaryPly(true)}) {
        for (std::size_t length = 0; length < full.size(); ++length) {
            write("cut.ply", full.substr(0, length));
            try {
                load("cut.ply");
                // Only a cut that removes nothing but the final newline leaves a complete file.
                EXPECT_EQ(full.find_first_not_of('\n', length), std::string::npos)
                    << "a truncated file loaded, length " << length;
            } catch (const engine::SceneError& e) {
                ASSERT_EQ(e.diagnostics().size(), 1u);
                ASSERT_EQ(e.diagnostics()[0].keyPath, "geometry.file") << e.what();
            }
        }
    }
}

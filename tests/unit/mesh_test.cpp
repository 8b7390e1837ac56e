// The "mesh" plugin, loaded from build/plugins: OBJ/MTL, PLY and STL files written by the tests into
// a temporary folder, the materials an MTL file asks for (made by fake material types
// registered here), and the errors malformed files give.

#include "expect_contains.h"
#include "plugin_test_support.h"
#include "render_support.h"

#include <engine/material.h>
#include <engine/raster.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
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

TEST_F(MeshPlugin, ObjProblemsAreErrorsAtTheFileKey) {
    write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    EXPECT_CONTAINS(loadError("range.obj"), (folder_ / "range.obj").string() + ": ");

    write("normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n");
    EXPECT_CONTAINS(loadError("normal.obj"), "normal");

    write("empty.obj", "# nothing\n");
    EXPECT_CONTAINS(loadError("empty.obj"), "no faces");

    write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n");
    EXPECT_CONTAINS(loadError("lines.obj"), "the file has no faces (only lines)");
}

TEST_F(MeshPlugin, FileMustExistAndHaveAKnownExtension) {
    write("model.3ds", "MM");
    const std::string message = loadError("model.3ds");
    EXPECT_CONTAINS(message, "unsupported mesh format \".3ds\"");
    EXPECT_CONTAINS(message, ".obj, .ply, .stl");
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
        {"ply\nformat ascii 1.0\n" + vertexHeader + faceHeader, "line 8: the header has no end_header line"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" + faceHeader + "end_header\n" + data,
         "line 3: element \"vertex\" has no property \"z\""},
        {"ply\nformat ascii 1.0\n" + vertexHeader + "element face 1\nproperty list uchar float vertex_indices\nend_header\n" + data,
         "line 7: face property \"vertex_indices\" must have an integer item type, not \"float\""},
        {"ply\nformat ascii 1.0\n" + faceHeader + "end_header\n3 0 1 2\n", "the file has no element \"vertex\""},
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

// ---------------------------------------------------------------------------------------
// Lenient import: a corpus of files with the quirks of real exporters. Each loads with a
// documented fallback and one warning (located at the file and line, at the scene's "file"
// key), and strict mode (the "strict" key or the host's --strict-import) turns the warning
// into the error.

namespace {

struct Quirk {
    std::string name;                                        // what exporters do
    std::vector<std::pair<std::string, std::string>> files;  // written first; the last is loaded
    std::string warning;                                     // the whole message
    int line;                                                // where it points, 0: the file
    std::string warnedFile;                                  // empty: the loaded one
};

std::string utf16(const std::string& ascii, bool bigEndian, bool mark) {
    std::string out = mark ? (bigEndian ? std::string("\xFE\xFF") : std::string("\xFF\xFE")) : std::string();
    for (const char c : ascii) {
        if (bigEndian) out += '\0';
        out += c;
        if (!bigEndian) out += '\0';
    }
    return out;
}

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

std::vector<Quirk> quirks() {
    const std::string cube = kCubeObj;
    const std::string red = "newmtl red\nKd 1 0 0\n";
    return {
        {"usemtl naming a material the MTL file does not define (3ds Max's \"Default\")",
         {{"m.mtl", red}, {"a.obj", "mtllib m.mtl\n" + std::string(kTriangleObj) + "usemtl Default\nf 1 2 3\n"}},
         "usemtl \"Default\": no material of that name in m.mtl; its faces get the default material", 5, ""},
        {"usemtl without any mtllib",
         {{"a.obj", std::string(kTriangleObj) + "usemtl wood\nf 1 2 3\n"}},
         "usemtl \"wood\": the file reads no material library; its faces get the default material", 4, ""},
        {"mtllib naming a file that is not there",
         {{"a.obj", "mtllib absent.mtl\n" + std::string(kTriangleObj) + "f 1 2 3\n"}},
         "mtllib \"absent.mtl\": the file is not found; faces using its materials get the default material", 1, ""},
        {"mtllib after the first usemtl",
         {{"m.mtl", red}, {"a.obj", "# exported\n" + std::string(kTriangleObj) + "usemtl red\nf 1 2 3\nmtllib m.mtl\n"}},
         "mtllib comes after the first usemtl (line 5); its materials apply to the whole file", 7, ""},
        {"mtllib with a Windows path",
         {{"m.mtl", red}, {"a.obj", "mtllib .\\m.mtl\n" + std::string(kTriangleObj) + "usemtl red\nf 1 2 3\n"}},
         "file names use '\\' as the path separator; read as '/'", 1, ""},
        {"mtllib with an absolute path of the exporting machine",
         {{"m.mtl", red}, {"a.obj", "mtllib C:/Users/artist/m.mtl\n" + std::string(kTriangleObj) + "usemtl red\nf 1 2 3\n"}},
         "mtllib \"C:/Users/artist/m.mtl\" is not there; read m.mtl beside the OBJ file", 1, ""},
        {"a texture path with backslashes",
         {{"textures/wall.png", "an image"}, {"m.mtl", "newmtl wall\nKd 1 1 1\nmap_Kd .\\textures\\wall.png\n"},
          {"a.obj", "mtllib m.mtl\n" + std::string(kTriangleObj) + "usemtl wall\nf 1 2 3\n"}},
         "file names use '\\' as the path separator; read as '/'", 3, "m.mtl"},
        {"a texture that is not there",
         {{"m.mtl", "newmtl wall\nKd 0.5 0.5 0.5\nmap_Kd wall.jpg\n"},
          {"a.obj", "mtllib m.mtl\n" + std::string(kTriangleObj) + "usemtl wall\nf 1 2 3\n"}},
         "material \"wall\": texture \"wall.jpg\" is not found; its Kd colour is used", 0, ""},
        {"an OBJ with a UTF-8 byte order mark", {{"a.obj", "\xEF\xBB\xBF" + cube}},
         "the file starts with a UTF-8 byte order mark; skipped", 1, ""},
        {"an OBJ in UTF-16 (Windows Notepad)", {{"a.obj", utf16(cube, false, true)}},
         "the file is UTF-16 (little-endian); decoded to UTF-8", 1, ""},
        {"an OBJ in UTF-16 big-endian without a byte order mark", {{"a.obj", utf16(cube, true, false)}},
         "the file is UTF-16 (big-endian, without a byte order mark); decoded to UTF-8", 1, ""},
        {"an OBJ with lines beside its faces",
         {{"a.obj", std::string(kTriangleObj) + "f 1 2 3\nl 1 2\nl 2 3\n"}},
         "2 line statements (l); skipped: lines are not rendered", 5, ""},
        {"an OBJ with points beside its faces",
         {{"a.obj", std::string(kTriangleObj) + "f 1 2 3\np 1\n"}},
         "1 points (p) beside the faces; skipped: the faces are the mesh", 5, ""},
        {"a PLY header line no standard defines (Blender 2.4)",
         {{"a.ply", "ply\nformat ascii 1.0\nCreated by Blender3D 249 - www.blender.org\nelement vertex 3\n"
                    "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                    "property list uchar uint vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"}},
         "a header line with the unknown keyword \"Created\"; skipped", 3, ""},
        {"a PLY with a UTF-8 byte order mark",
         {{"a.ply", "\xEF\xBB\xBFply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"}},
         "the file starts with a UTF-8 byte order mark; skipped", 1, ""},
        {"an STL with an empty solid (3ds Max, upper-case extension)",
         {{"A.STL", "solid empty\nendsolid empty\nsolid tri\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                    "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid tri\n"}},
         "solid \"empty\" is empty; it adds nothing", 1, ""},
        {"an STL without endsolid",
         {{"a.stl", "solid cut\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                    "endloop\nendfacet\n"}},
         "solid \"cut\" has no \"endsolid\"; it ends with the file", 1, ""},
    };
}

}  // namespace

TEST_F(MeshPlugin, ExporterQuirksLoadWithOneWarningEach) {
    for (const Quirk& quirk : quirks()) {
        SCOPED_TRACE(quirk.name);
        fs::remove_all(folder_);
        fs::create_directories(folder_ / "textures");
        for (const auto& [name, content] : quirk.files) write(name, content);
        const std::string loaded = quirk.files.back().first;
        services_.warnings.clear();
        const auto s = load(loaded);
        ASSERT_NE(s, nullptr);
        ASSERT_NE(s->triangles(), nullptr);
        EXPECT_GE(s->triangles()->triangleCount(), 1u);
        ASSERT_EQ(services_.warnings.size(), 1u);
        const engine::Diagnostic& warning = services_.warnings[0];
        EXPECT_EQ(warning.message, quirk.warning);
        EXPECT_EQ(warning.loc.file, (folder_ / (quirk.warnedFile.empty() ? loaded : quirk.warnedFile)).string());
        EXPECT_EQ(warning.loc.line, quirk.line);
        EXPECT_EQ(warning.keyPath, "geometry.file");
    }
}

TEST_F(MeshPlugin, StrictImportTurnsEachWarningIntoTheError) {
    for (const bool byKey : {true, false}) {
        for (const Quirk& quirk : quirks()) {
            SCOPED_TRACE(quirk.name + (byKey ? " (strict key)" : " (--strict-import)"));
            fs::remove_all(folder_);
            fs::create_directories(folder_ / "textures");
            for (const auto& [name, content] : quirk.files) write(name, content);
            const std::string loaded = quirk.files.back().first;
            services_.strict = !byKey;
            const std::string json = R"({"type": "mesh", "file": ")" + loaded + "\"" + (byKey ? R"(, "strict": true)" : "") + "}";
            const engine::Diagnostic d = creationError(json, folder_);
            EXPECT_EQ(d.keyPath, "geometry.file");
            const fs::path warned = folder_ / (quirk.warnedFile.empty() ? loaded : quirk.warnedFile);
            const std::string where = warned.string() + ": " + (quirk.line > 0 ? "line " + std::to_string(quirk.line) + ": " : "");
            const std::string problem = quirk.warning.substr(0, quirk.warning.find("; "));
            EXPECT_CONTAINS(d.message, where + problem + " (strict import)");
        }
    }
    // "strict": false wins over the host's flag.
    services_.strict = true;
    write("bom.obj", std::string("\xEF\xBB\xBF") + kCubeObj);
    EXPECT_NE(shape(R"({"type": "mesh", "file": "bom.obj", "strict": false})", folder_), nullptr);
}

TEST_F(MeshPlugin, FallbacksKeepWhatTheFileMeans) {
    // Unknown and missing materials: the default slot; known ones stay.
    write("m.mtl", "newmtl red\nKd 1 0 0\n");
    write("late.obj", std::string(kTriangleObj) + "usemtl red\nf 1 2 3\nusemtl Default\nf 1 2 3\nusemtl Default\nf 1 2 3\n"
                                                  "mtllib m.mtl\n");
    const auto late = load("late.obj");
    EXPECT_EQ(late->materialNames, (std::vector<std::string>{"red", ""}));
    EXPECT_EQ(late->triangles()->faceMaterials, (std::vector<std::uint32_t>{0, 1, 1}));
    EXPECT_EQ(fake(late->materials[0])->albedoColor, glm::vec3(1, 0, 0));
    // Each problem is one warning per file, however often it occurs.
    ASSERT_EQ(services_.warnings.size(), 2u);
    EXPECT_EQ(services_.warnings[0].message,
              "usemtl \"Default\": no material of that name in m.mtl; its faces get the default material (2 times, the "
              "first here)");
    EXPECT_EQ(services_.warnings[0].loc.line, 6);
    EXPECT_EQ(services_.warnings[1].message,
              "mtllib comes after the first usemtl (line 4); its materials apply to the whole file");

    // A Windows texture path finds the texture.
    fs::create_directories(folder_ / "textures");
    write("textures/wall.png", "an image");
    write("w.mtl", "newmtl wall\nmap_Kd .\\textures\\wall.png\n");
    write("w.obj", "mtllib w.mtl\n" + std::string(kTriangleObj) + "usemtl wall\nf 1 2 3\n");
    EXPECT_EQ(fake(load("w.obj")->materials[0])->albedoTextureFile, (folder_ / "textures/wall.png").lexically_normal());

    // A missing texture: Kd instead.
    write("t.mtl", "newmtl wood\nKd 0.5 0.25 0\nmap_Kd missing.png\n");
    write("t.obj", "mtllib t.mtl\n" + std::string(kTriangleObj) + "usemtl wood\nf 1 2 3\n");
    EXPECT_EQ(fake(load("t.obj")->materials[0])->albedoColor, glm::vec3(0.5f, 0.25f, 0.0f));

    // UTF-16 decodes to the same mesh; names with non-ASCII characters survive.
    write("u.obj", utf16(std::string("o caf\xC3\xA9\n") + kCubeObj, false, true));
    EXPECT_EQ(meshOf("u.obj").triangleCount(), 12u);
    write("odd.obj", utf16(kCubeObj, false, true) + "x");
    EXPECT_CONTAINS(loadError("odd.obj"), "looks like UTF-16 but has an odd number of bytes");

    // Faces, lines and points of one file are kept apart: the faces are the mesh.
    write("mixed.obj", std::string(kTriangleObj) + "v 5 5 5\nf 1 2 3\nl 1 4\np 4\n");
    const TriangleMesh mixed = meshOf("mixed.obj");
    EXPECT_EQ(mixed.triangleCount(), 1u);
    EXPECT_EQ(mixed.positions.size(), 3u) << "the line's and point's vertex is not in the mesh";
}

// ---------------------------------------------------------------------------------------
// Point clouds

TEST_F(MeshPlugin, PlyWithVerticesOnlyIsAPointCloudWithColours) {
    write("scan.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
                      "0 0 0 255 0 0\n2 0 0 0 255 0\n4 0 0 255 0 0\n");
    const auto s = shape(R"({"type": "mesh", "file": "scan.ply", "point_radius": 0.5})", folder_);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->triangles(), nullptr) << "procedural: one sphere per point";
    ASSERT_EQ(s->primitiveCount(), 3u);
    EXPECT_EQ(s->bounds().lower, glm::vec3(-0.5f));
    EXPECT_EQ(s->bounds().upper, glm::vec3(4.5f, 0.5f, 0.5f));
    EXPECT_EQ(s->primitiveBounds(1).lower, glm::vec3(1.5f, -0.5f, -0.5f));
    // One diffuse material per distinct colour (sRGB 255 is linear 1).
    ASSERT_EQ(s->materials.size(), 2u);
    EXPECT_EQ(fake(s->materials[0])->albedoColor, glm::vec3(1, 0, 0));
    EXPECT_EQ(fake(s->materials[1])->albedoColor, glm::vec3(0, 1, 0));
    EXPECT_EQ(s->materialNames[1], "point color 1");

    // A ray down onto the middle point hits its sphere's top with the point's colour slot.
    engine::Ray ray;
    ray.origin = glm::vec3(2, 5, 0);
    ray.direction = glm::vec3(0, -1, 0);
    engine::ShapeHit hit;
    ASSERT_TRUE(s->intersect(ray, 1, hit));
    EXPECT_FLOAT_EQ(hit.t, 4.5f);
    EXPECT_EQ(hit.shadingNormal, glm::vec3(0, 1, 0));
    EXPECT_EQ(hit.materialSlot, 1u);
    EXPECT_TRUE(s->occluded(ray, 1));
    EXPECT_FALSE(s->intersect(ray, 0, hit)) << "the ray passes beside the first point";

    // The rasterizer's form (its RasterShape extension): an octahedron per point, each face
    // with its point's slot.
    const engine::RasterShape* raster = engine::rasterShape(*s);
    ASSERT_NE(raster, nullptr) << "a point cloud the viewer cannot draw";
    const TriangleMesh octahedra = raster->tessellate(0.01f);
    EXPECT_EQ(octahedra.triangleCount(), 24u);
    EXPECT_EQ(octahedra.positions.size(), 18u);
    EXPECT_EQ(octahedra.faceMaterials[8], 1u);
    for (std::size_t t = 0; t < octahedra.triangleCount(); ++t) {
        const glm::vec3 a = octahedra.positions[octahedra.indices[3 * t]], b = octahedra.positions[octahedra.indices[3 * t + 1]],
                        c = octahedra.positions[octahedra.indices[3 * t + 2]];
        const glm::vec3 center(float(2 * (t / 8)), 0, 0);
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - center), 0.0f) << "outward, triangle " << t;
    }
    EXPECT_TRUE(services_.warnings.empty()) << "a point cloud is not a problem";
}

TEST_F(MeshPlugin, ObjPointCloudsFromVerticesOrPointStatements) {
    // MeshLab's coloured vertices, no faces: every vertex, default radius.
    write("cloud.obj", "v 0 0 0 1 0 0\nv 10 0 0 1 0 0\n");
    const auto cloud = load("cloud.obj");
    ASSERT_EQ(cloud->primitiveCount(), 2u);
    EXPECT_NEAR(cloud->bounds().upper.x - 10.0f, 0.05f, 1e-5f) << "default radius: 0.5% of the diagonal";
    ASSERT_EQ(cloud->materials.size(), 1u);
    EXPECT_EQ(fake(cloud->materials[0])->albedoColor, glm::vec3(1, 0, 0));

    // p statements pick their vertices; no colours, no materials.
    write("points.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\np 1 3\n");
    const auto points = shape(R"({"type": "mesh", "file": "points.obj", "point_radius": 0.1})", folder_);
    ASSERT_EQ(points->primitiveCount(), 2u);
    EXPECT_EQ(points->primitiveBounds(1).lower, glm::vec3(1.9f, -0.1f, -0.1f));
    EXPECT_TRUE(points->materials.empty());

    // point_radius on a file with faces is a mistake in the scene.
    write("cube.obj", kCubeObj);
    const engine::Diagnostic d = creationError(R"({"type": "mesh", "file": "cube.obj", "point_radius": 0.1})", folder_);
    EXPECT_EQ(d.keyPath, "geometry.point_radius");
    EXPECT_CONTAINS(d.message, "is for point clouds");
}

// ---------------------------------------------------------------------------------------
// STL

namespace {

// A binary STL of the given triangles (9 floats each); the header may start with "solid", as
// many exporters write it.
std::string binaryStl(const std::vector<std::array<float, 9>>& triangles, const std::string& header = "binary") {
    std::string out = header;
    out.resize(80, ' ');
    append<std::uint32_t>(out, std::uint32_t(triangles.size()), false);
    for (const auto& t : triangles) {
        for (int i = 0; i < 3; ++i) append(out, 0.0f, false);  // a normal the reader ignores
        for (const float f : t) append(out, f, false);
        append<std::uint16_t>(out, 0, false);
    }
    return out;
}

// The 12 triangles of the unit cube of kCubeObj, counter-clockwise from outside.
std::vector<std::array<float, 9>> cubeTriangles() {
    const float v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    std::vector<std::array<float, 9>> out;
    for (const auto& q : quads) {
        for (const auto& tri : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
            std::array<float, 9> t{};
            for (int c = 0; c < 3; ++c)
                for (int a = 0; a < 3; ++a) t[std::size_t(3 * c + a)] = v[tri[std::size_t(c)]][a];
            out.push_back(t);
        }
    }
    return out;
}

std::string asciiStl(const std::vector<std::array<float, 9>>& triangles, const std::string& name) {
    std::string out = "solid " + name + "\n";
    for (const auto& t : triangles) {
        out += "  facet normal 0 0 0\n    outer loop\n";
        for (int c = 0; c < 3; ++c)
            out += "      vertex " + std::to_string(t[3 * c]) + " " + std::to_string(t[3 * c + 1]) + " " +
                   std::to_string(t[3 * c + 2]) + "\n";
        out += "    endloop\n  endfacet\n";
    }
    return out + "endsolid " + name + "\n";
}

void expectWeldedCube(const TriangleMesh& mesh) {
    EXPECT_EQ(mesh.triangleCount(), 12u);
    EXPECT_EQ(mesh.positions.size(), 8u) << "corners welded";
    EXPECT_TRUE(mesh.normals.empty()) << "flat shaded";
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                        c = mesh.positions[mesh.indices[3 * t + 2]];
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - glm::vec3(0.5f)), 0.0f) << "triangle " << t;
    }
}

}  // namespace

TEST_F(MeshPlugin, StlAsciiAndBinaryGiveTheSameWeldedMesh) {
    const auto cube = cubeTriangles();
    write("ascii.stl", asciiStl({cube.begin(), cube.begin() + 6}, "bottom half") +
                           asciiStl({cube.begin() + 6, cube.end()}, "top half"));
    write("binary.stl", binaryStl(cube));
    write("solid_header.STL", binaryStl(cube, "solid exported by a CAD tool"));
    for (const char* file : {"ascii.stl", "binary.stl", "solid_header.STL"}) {
        SCOPED_TRACE(file);
        expectWeldedCube(meshOf(file));
    }
    EXPECT_TRUE(services_.warnings.empty());

    // Corners a rounding error apart weld; degenerate triangles that leaves are dropped.
    auto jittered = cube;
    jittered[3][0] += 2e-7f;
    jittered.push_back({0, 0, 0, 1e-7f, 0, 0, 0, 1, 0});
    write("jitter.stl", binaryStl(jittered));
    expectWeldedCube(meshOf("jitter.stl"));
    ASSERT_EQ(services_.warnings.size(), 1u);
    EXPECT_EQ(services_.warnings[0].message,
              "1 of 13 triangles are degenerate (two corners within the weld tolerance); dropped");
}

TEST_F(MeshPlugin, MalformedStlFilesAreErrors) {
    const std::string file = (folder_ / "bad.stl").string();
    write("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n");
    EXPECT_CONTAINS(loadError("bad.stl"), file + ": line 4: expected a finite number, got \"zero\"");
    write("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n");
    EXPECT_CONTAINS(loadError("bad.stl"), file + ": line 6: expected \"vertex\", got \"endloop\"");
    write("bad.stl", "solid x\nendsolid x\n");
    EXPECT_CONTAINS(loadError("bad.stl"), file + ": the file has no triangles");
    write("bad.stl", "short");
    EXPECT_CONTAINS(loadError("bad.stl"), "fewer than the 84 of a binary STL's header");
    // A count far beyond the file's size is refused before anything is allocated.
    std::string huge = binaryStl(cubeTriangles());
    huge[80] = huge[81] = huge[82] = huge[83] = '\xFF';
    write("bad.stl", huge);
    EXPECT_CONTAINS(loadError("bad.stl"), file + ": the binary STL declares 4294967295 triangles, which need "
                                                 "214748364834 bytes, but the file has 684");
    // Trailing bytes are a warning.
    write("tail.stl", binaryStl(cubeTriangles()) + "junk");
    expectWeldedCube(meshOf("tail.stl"));
    ASSERT_EQ(services_.warnings.size(), 1u);
    EXPECT_EQ(services_.warnings[0].message, "4 bytes after the 12 triangles the binary STL declares; ignored");
}

TEST_F(MeshPlugin, TruncatedStlFilesAreErrorsNotCrashes) {
    for (const std::string& full : {asciiStl(cubeTriangles(), "cube"), binaryStl(cubeTriangles())}) {
        for (std::size_t length = 0; length + 1 < full.size(); ++length) {
            write("cut.stl", full.substr(0, length));
            try {
                load("cut.stl");
            } catch (const engine::SceneError& e) {
                ASSERT_EQ(e.diagnostics().size(), 1u);
                ASSERT_EQ(e.diagnostics()[0].keyPath, "geometry.file") << e.what();
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Through the scene loader and the ray tracer

TEST(MeshImport, SceneLoaderCollectsWarningsAndStrictImportRefuses) {
    const fs::path folder = engine_test::testOutputFolder("scenes");
    std::ofstream(folder / "bom_cube.obj", std::ios::binary) << "\xEF\xBB\xBF" << kCubeObj;
    const std::string text = R"({"version": 1, "geometries": {"cube": {"type": "mesh", "file": "bom_cube.obj"}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0]}],
      "nodes": [{"name": "cube", "geometry": "cube"}]})";
    const auto scene = engine_test::loadSceneText(text, "mesh_import_warnings");
    ASSERT_EQ(scene->importWarnings.size(), 1u);
    EXPECT_EQ(scene->importWarnings[0].toString(),
              (folder / "bom_cube.obj").string() +
                  ":1: geometries.cube.file: the file starts with a UTF-8 byte order mark; skipped");

    try {
        engine::loadScene(folder / "mesh_import_warnings.json", engine_test::fullRegistry(), engine::SceneLoadOptions{true});
        FAIL() << "strict import loaded a file with a byte order mark";
    } catch (const engine::SceneError& e) {
        ASSERT_EQ(e.diagnostics().size(), 1u);
        EXPECT_EQ(e.diagnostics()[0].keyPath, "geometries.cube.file");
        EXPECT_CONTAINS(e.diagnostics()[0].message, "line 1: the file starts with a UTF-8 byte order mark (strict import)");
    }
}

TEST(MeshImport, PointCloudsRenderAsColouredSpheres) {
    const fs::path folder = engine_test::testOutputFolder("scenes");
    std::ofstream(folder / "three_points.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                                  "property float y\nproperty float z\nproperty uchar red\n"
                                                  "property uchar green\nproperty uchar blue\nend_header\n"
                                                  "-1 0 0 255 0 0\n0 0 0 0 255 0\n1 0 0 255 0 0\n";
    const double radius = 0.3;
    const auto scene = engine_test::loadSceneText(R"({"version": 1,
      "render": {"width": 200, "height": 200, "spp": 1},
      "geometries": {"cloud": {"type": "mesh", "file": "three_points.ply", "point_radius": 0.3}},
      "cameras": [{"name": "c", "type": "orthographic", "from": [0, 0, 10], "to": [0, 0, 0], "height": 4}],
      "nodes": [{"name": "cloud", "geometry": "cloud"}]})",
                                                  "point_cloud_render");
    EXPECT_TRUE(scene->importWarnings.empty());
    const auto result = engine_test::renderScene(*scene, scene->settings, {engine::Aov::Albedo}, true);
    double covered = 0.0;
    for (const float value : result.mask.pixels) covered += value > 0.5f ? 1.0 : 0.0;
    const double pixelArea = (4.0 / 200.0) * (4.0 / 200.0);
    const double expected = 3.0 * 3.14159265358979 * radius * radius / pixelArea;
    // Discs 15 pixels across: counting pixel centres is within a few percent of the area.
    EXPECT_NEAR(covered, expected, 0.03 * expected) << "three discs of radius " << radius;
    ASSERT_EQ(result.aovs.size(), 1u);
    const engine::Image& albedo = result.aovs[0].second;
    // The middle point is green, the outer ones (50 pixels to either side) red.
    const float* middle = albedo.at(100, 100);
    EXPECT_GT(middle[1], 0.5f);
    EXPECT_LT(middle[0], 0.1f);
    for (const int x : {50, 150}) {
        const float* outer = albedo.at(x, 100);
        EXPECT_GT(outer[0], 0.5f) << "x " << x;
        EXPECT_LT(outer[1], 0.1f) << "x " << x;
    }
}

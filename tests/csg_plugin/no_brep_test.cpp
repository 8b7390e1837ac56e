// A csg plugin built without CGAL and OpenVDB: "representation": "brep" is a scene error at
// that key which says the build has no B-rep support (docs/csg.md).

#include "brep_shape.h"

#include <engine/document.h>
#include <engine/error.h>
#include <engine/registry.h>

#include <gtest/gtest.h>

#include <string>

namespace {

TEST(CsgPluginWithoutBrep, TheBrepRepresentationIsAnErrorAtItsKey) {
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::BasicHostServices services(registry);
    const engine::Properties properties(
        engine::parseJson(R"({"type": "csg", "solid": {"type": "box"}, "representation": "brep"})", "scene.json"),
        "geometries.part", {});
    const csg::Representation representation = csg::readRepresentation(properties);
    ASSERT_TRUE(representation.brep);
    try {
        csg::brepShape(csg::readSolid(properties, services), representation, properties);
        FAIL() << "a B-rep from a build without B-rep support";
    } catch (const engine::SceneError& e) {
        ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
        const engine::Diagnostic& d = e.diagnostics().front();
        EXPECT_EQ(d.keyPath, "geometries.part.representation");
        EXPECT_EQ(d.loc.line, 1);
        EXPECT_NE(d.message.find("no B-rep support"), std::string::npos) << d.message;
    }
}

}  // namespace

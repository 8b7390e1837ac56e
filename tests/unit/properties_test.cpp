// Properties: typed reads, ranges, located error messages and unused-key reports.

#include "expect_contains.h"

#include <engine/properties.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using engine::Properties;
using engine::Range;
using engine::SceneError;

namespace {

Properties bag(const std::string& json, const std::string& keyPath = "materials.red",
               const std::filesystem::path& baseDir = {}) {
    return Properties(engine::parseJson(json, "scene.json"), keyPath, baseDir);
}

// Runs `f`, expecting a SceneError, and returns its text.
template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const SceneError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no SceneError";
    return {};
}


}  // namespace

TEST(Range, ContainsAndDescribe) {
    EXPECT_TRUE(Range::positive().contains(0.1));
    EXPECT_FALSE(Range::positive().contains(0.0));
    EXPECT_TRUE(Range::nonNegative().contains(0.0));
    EXPECT_FALSE(Range::unit().contains(1.5));
    EXPECT_FALSE(Range{}.contains(std::nan("")));
    EXPECT_EQ(Range::positive().describe(), "> 0");
    EXPECT_EQ(Range::nonNegative().describe(), ">= 0");
    EXPECT_EQ(Range::unit().describe(), "in [0, 1]");
    EXPECT_EQ((Range{0.0, 4.0, true}).describe(), "in (0, 4]");
    EXPECT_EQ((Range{-std::numeric_limits<double>::infinity(), 2.5}).describe(), "<= 2.5");
}

TEST(Properties, ReadsEverySupportedType) {
    Properties p = bag(R"({"b": true, "i": 3, "f": 0.5, "d": 0.25, "s": "x", "v2": [1, 2], "v3": [1, 2, 3],
                          "v4": [1, 2, 3, 4], "iv": [4, 5], "fl": [0.5, 1.5], "sl": ["a", "b"]})");
    EXPECT_TRUE(p.get<bool>("b", false));
    EXPECT_EQ(p.get<int>("i", 0), 3);
    EXPECT_FLOAT_EQ(p.get<float>("f", 0.f), 0.5f);
    EXPECT_DOUBLE_EQ(p.getRequired<double>("d"), 0.25);
    EXPECT_EQ(p.getRequired<std::string>("s"), "x");
    EXPECT_EQ(p.get<glm::vec2>("v2", {}), glm::vec2(1, 2));
    EXPECT_EQ(p.get<glm::vec3>("v3", {}), glm::vec3(1, 2, 3));
    EXPECT_EQ(p.get<glm::vec4>("v4", {}), glm::vec4(1, 2, 3, 4));
    EXPECT_EQ(p.get<glm::ivec2>("iv", {}), glm::ivec2(4, 5));
    EXPECT_EQ(p.get<std::vector<float>>("fl", {}), (std::vector<float>{0.5f, 1.5f}));
    EXPECT_EQ(p.get<std::vector<std::string>>("sl", {}), (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(p.get<int>("absent", 7), 7);
    EXPECT_FALSE(p.getOptional<float>("absent").has_value());
    EXPECT_EQ(p.getOptional<int>("i"), 3);
    EXPECT_TRUE(p.unusedKeys().empty());
}

TEST(Properties, TypeErrorsAreLocatedWithKeyPath) {
    Properties p = bag("{\n  \"radius\": \"big\",\n  \"n\": 2.5,\n  \"v\": [1, 2],\n  \"c\": [1, \"x\", 3]\n}");
    EXPECT_CONTAINS(errorOf([&] { p.get<float>("radius", 1.f); }),
                    "scene.json:2:13: materials.red.radius: expected a number, got a string");
    EXPECT_CONTAINS(errorOf([&] { p.get<int>("n", 0); }), "scene.json:3:8: materials.red.n: expected an integer, got 2.5");
    EXPECT_CONTAINS(errorOf([&] { p.get<glm::vec3>("v", {}); }),
                    "scene.json:4:8: materials.red.v: expected an array of 3 numbers, got an array of 2");
    EXPECT_CONTAINS(errorOf([&] { p.get<glm::vec3>("c", {}); }),
                    "scene.json:5:12: materials.red.c[1]: expected a number, got a string");
    EXPECT_CONTAINS(errorOf([&] { p.getRequired<float>("absent"); }),
                    "scene.json:1:1: materials.red.absent: required key is missing");
}

TEST(Properties, RangesApplyToNumbersAndComponents) {
    Properties p = bag(R"({"r": 0, "v": [0.5, 2, 0], "big": 1e300})");
    EXPECT_CONTAINS(errorOf([&] { p.get<float>("r", 1.f, Range::positive()); }), "materials.red.r: must be > 0, got 0");
    EXPECT_CONTAINS(errorOf([&] { p.get<glm::vec3>("v", {}, Range::unit()); }),
                    "materials.red.v[1]: must be in [0, 1], got 2");
    EXPECT_CONTAINS(errorOf([&] { p.get<float>("big", 0.f); }), "is too large");
    EXPECT_DOUBLE_EQ(p.get<double>("big", 0.0), 1e300);
}

TEST(Properties, Colours) {
    Properties p = bag("{\"grey\": 0.5, \"rgb\": [0.1, 0.2, 0.3], \"neg\": [1, -1, 0],\n \"albedo\": \"red\"}");
    EXPECT_EQ(p.getColor("grey", {}), glm::vec3(0.5f));
    EXPECT_EQ(p.getColor("rgb", {}), glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(p.getColor("absent", glm::vec3(1, 0, 0)), glm::vec3(1, 0, 0));
    EXPECT_CONTAINS(errorOf([&] { p.getColor("neg", {}); }), "materials.red.neg[1]: colour components must be >= 0, got -1");
    EXPECT_CONTAINS(errorOf([&] { p.getColor("albedo", {}); }),
                    "scene.json:2:12: materials.red.albedo: expected a colour (a number or [r, g, b]), got a string");
}

TEST(Properties, EnumListsChoicesAndSuggests) {
    Properties p = bag(R"({"filter": "gausian", "mode": "box"})", "render");
    EXPECT_EQ(p.getEnum("mode", "gaussian", {"gaussian", "box"}), "box");
    EXPECT_EQ(p.getEnum("absent", "gaussian", {"gaussian", "box"}), "gaussian");
    EXPECT_CONTAINS(errorOf([&] { p.getEnum("filter", "gaussian", {"gaussian", "box"}); }),
                    "render.filter: unknown value \"gausian\"; expected one of \"gaussian\", \"box\" (did you mean 'gaussian'?)");
}

TEST(Properties, PathsResolveAgainstBaseDir) {
    const auto dir = std::filesystem::temp_directory_path() / "engine_properties_test";
    std::filesystem::create_directories(dir);
    { std::ofstream(dir / "tex.png") << "x"; }
    Properties p = bag(R"({"file": "tex.png", "missing": "nope.png"})", "textures.wood", dir);
    EXPECT_EQ(p.getPath("file"), (dir / "tex.png").lexically_normal());
    const std::string message = errorOf([&] { p.getPath("missing"); });
    EXPECT_CONTAINS(message, "textures.wood.missing: file not found: \"nope.png\"");
    EXPECT_CONTAINS(message, (dir / "nope.png").string());
    EXPECT_FALSE(p.getOptionalPath("absent").has_value());
    std::filesystem::remove_all(dir);
}

TEST(Properties, UnusedKeysSuggestRequestedOnes) {
    Properties p = bag("{\n  \"type\": \"sphere\",\n  \"radus\": 2,\n  \"colour\": 1\n}", "geometries.ball");
    p.getRequired<std::string>("type");
    p.get<float>("radius", 1.f);  // absent: the misspelt key is what was written
    const auto unused = p.unusedKeys();
    ASSERT_EQ(unused.size(), 2u);
    EXPECT_EQ(unused[0].toString(), "scene.json:3:3: geometries.ball.radus: unknown key 'radus' (did you mean 'radius'?)");
    EXPECT_EQ(unused[1].toString(), "scene.json:4:3: geometries.ball.colour: unknown key 'colour'");
    EXPECT_THROW(p.checkAllUsed(), SceneError);
}

TEST(Properties, NestedObjectsShareUsage) {
    Properties p = bag(R"({"inner": {"a": 1, "b": 2}, "list": [{"x": 1}, {"y": 2}]})", "root");
    Properties inner = p.getObject("inner");
    EXPECT_EQ(inner.keyPath(), "root.inner");
    inner.get<int>("a", 0);
    std::vector<Properties> list = p.getObjectArray("list");
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[1].keyPath(), "root.list[1]");
    list[0].get<int>("x", 0);
    const auto unused = p.unusedKeys();
    ASSERT_EQ(unused.size(), 2u);
    EXPECT_EQ(unused[0].keyPath, "root.inner.b");
    EXPECT_EQ(unused[1].keyPath, "root.list[1].y");
    // A nested bag reports only its own part.
    EXPECT_EQ(inner.unusedKeys().size(), 1u);
    EXPECT_CONTAINS(errorOf([&] { p.getObjectArray("inner"); }), "root.inner: expected an array of objects, got an object");
    EXPECT_CONTAINS(errorOf([&] { p.getObject("absent"); }), "root.absent: required key is missing");
}

TEST(Properties, HasAndValueDoNotMarkUsed) {
    Properties p = bag(R"({"a": 1, "b": [1]})");
    EXPECT_TRUE(p.has("a"));
    EXPECT_FALSE(p.has("zzz"));
    EXPECT_EQ(p.value().members().size(), 2u);
    EXPECT_EQ(p.unusedKeys().size(), 2u);
    ASSERT_NE(p.getValue("b"), nullptr);
    EXPECT_TRUE(p.getValue("b")->isArray());
    EXPECT_EQ(p.unusedKeys().size(), 1u);
}

TEST(Properties, ErrorIsLocatedAtKeyOrObject) {
    Properties p = bag("{\n \"k\": 5}", "lights[0]");
    EXPECT_EQ(p.error("k", "bad").diagnostics().at(0).toString(), "scene.json:2:7: lights[0].k: bad");
    EXPECT_EQ(p.error("nope", "bad").diagnostics().at(0).toString(), "scene.json:1:1: lights[0].nope: bad");
    EXPECT_EQ(p.error("bad").diagnostics().at(0).toString(), "scene.json:1:1: lights[0]: bad");
}

TEST(Properties, WithAddsKeyAndSharesUsage) {
    Properties p = bag(R"({"type": "mtl", "kd": 0.5})");
    p.getRequired<std::string>("type");
    Properties q = p.with("albedo", engine::Value::makeNumber(0.25));
    EXPECT_FLOAT_EQ(q.get<float>("albedo", 0.f), 0.25f);
    EXPECT_EQ(q.error("albedo", "x").diagnostics().at(0).loc.line, 1);  // counts as written at the object
    q.get<float>("kd", 0.f);
    EXPECT_TRUE(q.unusedKeys().empty());
    EXPECT_TRUE(p.unusedKeys().empty());  // "kd" was read through the copy
    EXPECT_FALSE(p.has("albedo"));
}

TEST(Properties, RejectsNonObject) {
    EXPECT_CONTAINS(errorOf([] { Properties(engine::parseJson("[1]", "scene.json"), "materials.x", {}); }),
                    "scene.json:1:1: materials.x: expected an object, got an array");
}

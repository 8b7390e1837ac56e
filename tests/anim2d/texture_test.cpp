// The morph texture plugin, loaded from build/plugins: the first image before "start", the
// second after "start" + "duration", an in-between at the middle, and located errors.

#include "anim2d_test_support.h"
#include "plugin_test_support.h"

#include <engine/texture.h>

#include <gtest/gtest.h>

namespace {

class MorphTexture : public plugintest::PluginTest {
protected:
    MorphTexture() : PluginTest("morph") {}

    void SetUp() override {
        PluginTest::SetUp();
        folder = anim2dtest::testFolder();
        // Two 4x2 colour images with different pixels and a line that moves between them.
        const auto first = anim2dtest::makeImage(4, 2, 3, [](int x, int y, int c) { return 0.1f * float(x + 4 * y) + 0.05f * float(c); });
        const auto second = anim2dtest::makeImage(4, 2, 3, [](int x, int y, int c) { return 0.9f - 0.1f * float(x + 4 * y) - 0.02f * float(c); });
        const engine::WriteOptions exact{engine::PixelFormat::Float, true};
        engine::writeImage(folder / "first.exr", first, exact);
        engine::writeImage(folder / "second.exr", second, exact);
        anim2dtest::writeText(folder / "lines.json", R"({"lines": [{"source": [0, 0, 4, 0], "target": [1, 0, 5, 1]}]})");
    }

    std::shared_ptr<engine::Texture> texture(const std::string& json) {
        return std::dynamic_pointer_cast<engine::Texture>(
            registry_.create(engine::Category::Texture, plugintest::parseProperties(json, folder), services_));
    }

    static glm::vec3 at(const engine::Texture& texture, glm::vec2 uv, double time) {
        engine::TextureCoord coord;
        coord.uv = uv;
        coord.time = time;
        return texture.eval(coord);
    }

    std::filesystem::path folder;
};

TEST_F(MorphTexture, RunsFromTheFirstImageToTheSecondOverItsDuration) {
    const auto morph = texture(R"({"type": "morph", "first": "first.exr", "second": "second.exr", "lines": "lines.json",
                                   "start": 2, "duration": 4})");
    ASSERT_TRUE(morph);
    EXPECT_EQ(morph->resolution(), glm::ivec2(4, 2));
    const engine::Image first = engine::readImage(folder / "first.exr"), second = engine::readImage(folder / "second.exr");
    // uv (0, 0) is the bottom-left corner: pixel (x, y) has its centre at ((x + 0.5) / 4, 1 - (y + 0.5) / 2).
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 4; ++x) {
            const glm::vec2 uv((x + 0.5f) / 4.0f, 1.0f - (y + 0.5f) / 2.0f);
            for (const double before : {-1.0, 2.0}) EXPECT_EQ(at(*morph, uv, before), glm::vec3(first.at(x, y)[0], first.at(x, y)[1], first.at(x, y)[2]));
            for (const double after : {6.0, 100.0}) EXPECT_EQ(at(*morph, uv, after), glm::vec3(second.at(x, y)[0], second.at(x, y)[1], second.at(x, y)[2]));
        }
    }
    const glm::vec3 middle = at(*morph, {0.375f, 0.75f}, 4.0);
    EXPECT_NE(middle, at(*morph, {0.375f, 0.75f}, 2.0));
    EXPECT_NE(middle, at(*morph, {0.375f, 0.75f}, 6.0));
}

TEST_F(MorphTexture, ErrorsNameTheKey) {
    const auto error = [&](const std::string& json) {
        return anim2dtest::errorOf([&] { texture(json); });
    };
    const std::string duration = error(R"({"type": "morph", "first": "first.exr", "second": "second.exr", "lines": "lines.json", "duration": 0})");
    EXPECT_NE(duration.find("geometry.duration:"), std::string::npos) << duration;
    engine::writeImage(folder / "small.exr", anim2dtest::makeImage(2, 2, 3, [](int, int, int) { return 0.5f; }));
    const std::string size = error(R"({"type": "morph", "first": "first.exr", "second": "small.exr", "lines": "lines.json"})");
    EXPECT_NE(size.find("geometry.second:"), std::string::npos) << size;
    EXPECT_NE(size.find("same size"), std::string::npos) << size;
    anim2dtest::writeText(folder / "bad.json", "{\"lines\": 3}");
    const std::string lines = error(R"({"type": "morph", "first": "first.exr", "second": "second.exr", "lines": "bad.json"})");
    EXPECT_NE(lines.find("bad.json:1:11: lines:"), std::string::npos) << lines;
}

}  // namespace

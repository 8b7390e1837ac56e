// The "morph" texture: two images morphed into each other by Beier–Neely feature lines as
// scene time runs from "start" to "start" + "duration" (docs/2d-animation.md).

#include <anim2d/morph.h>

#include <engine/error.h>
#include <engine/image.h>
#include <engine/plugin.h>
#include <engine/properties.h>
#include <engine/texture.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {

// Each in-between is evaluated where it is looked up, so the texture costs no memory beyond
// its two images and is exact at any resolution; it does not filter over the pixel
// footprint.
class MorphTexture final : public engine::Texture {
public:
    MorphTexture(anim2d::Morph morph, double start, double duration, bool repeat)
        : morph_(std::move(morph)), start_(start), duration_(duration), repeat_(repeat),
          average_(0.5f * (meanColour(morph_.first()) + meanColour(morph_.second()))) {}

    glm::vec3 eval(const engine::TextureCoord& coord) const override {
        glm::dvec2 uv(coord.uv);
        uv = repeat_ ? uv - glm::floor(uv) : glm::clamp(uv, 0.0, 1.0);
        // uv (0, 0) is the image's bottom-left corner, as for image textures; pixel rows run down.
        const glm::dvec2 pixel(uv.x * morph_.width(), (1.0 - uv.y) * morph_.height());
        float value[anim2d::Morph::kMaxChannels];
        morph_.sample(pixel, (coord.time - start_) / duration_, value);  // sample() clamps t to [0, 1]
        return colourOf(value, morph_.channels());
    }
    glm::vec3 average() const override { return average_; }
    glm::ivec2 resolution() const override { return {morph_.width(), morph_.height()}; }
    bool changesOverTime() const override { return true; }

private:
    // Grey (and alpha) spreads over R, G and B; alpha is not a colour and is left out.
    static glm::vec3 colourOf(const float* value, int channels) {
        return channels >= 3 ? glm::vec3(value[0], value[1], value[2]) : glm::vec3(value[0]);
    }
    static glm::vec3 meanColour(const engine::Image& image) {
        glm::dvec3 sum(0.0);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) sum += glm::dvec3(colourOf(image.at(x, y), image.channels));
        return glm::vec3(sum / (double(image.width) * double(image.height)));
    }

    anim2d::Morph morph_;
    double start_, duration_;
    bool repeat_;
    glm::vec3 average_;
};

engine::Image readImageAt(const engine::Properties& p, std::string_view key) {
    const std::filesystem::path path = p.getPath(key);
    try {
        return engine::readImage(path);
    } catch (const engine::Error& e) {
        throw p.error(key, e.what());
    }
}

std::shared_ptr<engine::Texture> createMorph(const engine::Properties& p, engine::HostServices&) {
    engine::Image first = readImageAt(p, "first");
    engine::Image second = readImageAt(p, "second");
    const std::filesystem::path linesFile = p.getPath("lines");
    anim2d::FeatureLineSet lines = anim2d::readFeatureLines(linesFile);  // its errors name the lines file
    const double start = p.get<double>("start", 0.0);
    const double duration = p.get<double>("duration", 1.0, engine::Range::positive());
    const bool repeat = p.getEnum("wrap", "repeat", {"repeat", "clamp"}) == "repeat";
    try {
        return std::make_shared<MorphTexture>(anim2d::Morph(std::move(first), std::move(second), std::move(lines)), start, duration, repeat);
    } catch (const engine::Error& e) {
        throw p.error("second", e.what());
    }
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Texture>("morph", "Beier-Neely morph of two images over scene time {first, second, lines, start, duration, wrap}",
                                   &createMorph);
}

}  // namespace

ENGINE_PLUGIN("morph", "A texture that morphs one image into another over time (Beier-Neely feature lines)", registerTypes)

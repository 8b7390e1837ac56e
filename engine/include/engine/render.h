#pragma once

// Offline rendering of one frame: the evaluated scene, an accelerator and an integrator,
// run over image tiles on all cores. Deterministic: every pixel sample has its own random
// stream, so any thread count gives the same image.

#include <engine/accelerator.h>
#include <engine/api.h>
#include <engine/image.h>
#include <engine/registry.h>
#include <engine/scene.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace engine {

// Extra images on request (render --aov).
enum class Aov { Depth, Normal, Albedo, ObjectId, Coverage };
ENGINE_API const char* aovName(Aov aov);                 // "depth", "normal", ...
ENGINE_API Aov parseAov(const std::string& name);        // throws engine::Error listing the names

// The running sums of a progressive render over `region`, kept between passes (and in
// checkpoint files, render --checkpoint) so that passes add up to the image one pass of all
// the samples gives, bit for bit: each pixel's samples are summed in double precision in
// sample order, as a single pass sums them, and divided only when the image is made.
struct ENGINE_API SampleSums {
    int width = 0;
    int height = 0;
    std::int64_t samples = 0;             // samples per pixel summed so far
    std::vector<double> radiance;         // 3 per pixel, rows top to bottom
    std::vector<std::uint32_t> kept;      // finite samples per pixel
    std::vector<std::uint32_t> covered;   // samples whose camera ray hit geometry (with the coverage AOV)
    std::uint64_t discarded = 0;          // samples dropped as non-finite

    SampleSums() = default;
    SampleSums(int width, int height);    // no samples yet
};

struct RenderRequest {
    RenderSettings settings;                // size, samples, integrator, filter
    double time = 0.0;                      // seconds
    std::vector<Aov> aovs;
    bool mask = false;                      // also produce RenderResult::mask
    // Index of the first sample: passes of N samples starting at 0, N, 2N, ... average to
    // the image one pass of all the samples gives (progressive rendering).
    std::int64_t firstSample = 0;
    // The part of the image to render (render --tile): every pixel gets exactly the samples
    // it gets in a whole render, and the result's images are region.width x region.height.
    // Empty (the default): the whole image.
    PixelRect region;
    // Adds this render's samples to these sums (of region's size, with sums->samples equal to
    // firstSample) and makes the images from all of them. A cancelled render leaves some
    // pixels added to and others not: the sums must then be dropped.
    SampleSums* sums = nullptr;
    // Varies every pixel's random stream: renders with different seeds differ only by Monte
    // Carlo noise (the golden tests measure it). 0, the default, is the engine's own image.
    std::uint64_t seed = 0;
    // Renders through this camera instead of the scene's (an interactive view), placed by
    // worldFromCamera.
    std::shared_ptr<const Camera> camera;
    glm::mat4 worldFromCamera{1.0f};
    int threads = 0;                        // 0: every core
    const std::atomic<bool>* cancel = nullptr;  // polled between tiles
    std::function<void(int tilesDone, int tilesTotal)> progress;  // called from worker threads, serialized
};

struct RenderResult {
    Image color;                            // RGB, linear
    Image mask;                             // 1 channel: 1 where the pixel-centre camera ray hits geometry
    std::vector<std::pair<Aov, Image>> aovs;
    AcceleratorStats accelerator;
    bool acceleratorBuilt = false;          // false: the previous render's scene and accelerator served (same time and camera)
    double seconds = 0.0;                   // tracing time, excluding the accelerator build
    std::uint64_t discardedSamples = 0;     // samples dropped because their radiance was not finite
    bool cancelled = false;
};

class ENGINE_API Renderer {
public:
    Renderer(const Scene& scene, const Registry& registry);
    ~Renderer();

    // Evaluates the scene at request.time, builds the accelerator and renders; a render of
    // the same time and scene camera as the previous one reuses both.
    RenderResult render(const RenderRequest& request);

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace engine

// The offline renderer: tiles of pixels on a TBB task arena, one random stream per pixel, and
// filter importance sampling so that every sample lands in exactly one pixel with weight 1.
// Together these make the image independent of the thread count and of the tile order.

#include <engine/integrator.h>
#include <engine/render.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <vector>
#include <utility>

namespace engine {

const char* aovName(Aov aov) {
    switch (aov) {
        case Aov::Depth: return "depth";
        case Aov::Normal: return "normal";
        case Aov::Albedo: return "albedo";
        case Aov::ObjectId: return "objectid";
        case Aov::Coverage: return "coverage";
    }
    return "?";
}

Aov parseAov(const std::string& name) {
    for (Aov aov : {Aov::Depth, Aov::Normal, Aov::Albedo, Aov::ObjectId, Aov::Coverage})
        if (name == aovName(aov)) return aov;
    throw Error("unknown AOV '" + name + "' (choose from depth, normal, albedo, objectid, coverage)");
}

namespace {

constexpr int kTileSize = 32;

// Inverse CDF of the pixel filter along one axis, tabulated. Sampling offsets from the filter
// (instead of weighting splatted samples) keeps every sample inside one pixel's estimate.
class FilterSampler {
public:
    FilterSampler(PixelFilter filter, float radius) : radius_(radius), box_(filter == PixelFilter::Box) {
        if (box_) return;
        // Truncated Gaussian, sigma = radius / 3, minus its value at the radius so it reaches 0.
        const float sigma = radius / 3.0f;
        const float edge = std::exp(-radius * radius / (2.0f * sigma * sigma));
        std::vector<double> cdf(kCells + 1, 0.0);
        for (int i = 0; i < kCells; ++i) {
            const float x = -radius + (i + 0.5f) * (2.0f * radius / kCells);
            cdf[i + 1] = cdf[i] + std::max(0.0f, std::exp(-x * x / (2.0f * sigma * sigma)) - edge);
        }
        cdf_.resize(cdf.size());
        for (std::size_t i = 0; i < cdf.size(); ++i) cdf_[i] = float(cdf[i] / cdf.back());
    }

    // An offset from the pixel centre, in pixels, for u in [0, 1).
    float sample(float u) const {
        if (box_) return (2.0f * u - 1.0f) * radius_;
        const auto cell = std::size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()) - 1;
        const std::size_t i = std::min<std::size_t>(cell, kCells - 1);
        const float width = cdf_[i + 1] - cdf_[i];
        const float within = width > 0.0f ? (u - cdf_[i]) / width : 0.5f;
        return -radius_ + (float(i) + within) * (2.0f * radius_ / kCells);
    }

private:
    static constexpr int kCells = 256;
    float radius_;
    bool box_;
    std::vector<float> cdf_;
};

// A 64-bit mix (splitmix64's finalizer) so neighbouring pixels get unrelated streams.
std::uint64_t mix(std::uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return x;
}

// mix(0) is 0, so request seed 0 leaves every stream as it was before seeds existed.
std::uint64_t pixelSeed(int x, int y, double time, std::uint64_t requestSeed) {
    std::uint64_t timeBits;
    static_assert(sizeof timeBits == sizeof time);
    std::memcpy(&timeBits, &time, sizeof time);
    return mix(mix(std::uint64_t(std::uint32_t(x)) | (std::uint64_t(std::uint32_t(y)) << 32)) ^ mix(timeBits)) ^
           mix(requestSeed);
}

// The integrator or accelerator a render asks for, with the parameters the scene gave it.
std::shared_ptr<SceneObject> createChosen(const Registry& registry, HostServices& services, Category category,
                                          const RenderObjectChoice& choice, const char* keyPath) {
    const Properties parameters = choice.parameters ? *choice.parameters : Properties(Value::makeObject(), keyPath, {});
    return registry.create(category, choice.type, parameters, services);
}

// Whether an object made for `made` serves `wanted`: the same type with the same parameters.
bool sameChoice(const RenderObjectChoice& made, const RenderObjectChoice& wanted) {
    const auto object = [](const RenderObjectChoice& c) { return c.parameters ? &c.parameters->value() : nullptr; };
    return made.type == wanted.type && object(made) == object(wanted);
}

Image makeAovImage(Aov aov, int width, int height) {
    switch (aov) {
        case Aov::Normal:
        case Aov::Albedo: {
            Image image(width, height, 3);
            image.channelNames = aov == Aov::Normal ? std::vector<std::string>{"N.x", "N.y", "N.z"}
                                                    : std::vector<std::string>{"R", "G", "B"};
            return image;
        }
        case Aov::Depth: {
            Image image(width, height, 1);
            image.channelNames = {"Z"};
            return image;
        }
        case Aov::ObjectId: {
            Image image(width, height, 1);
            image.channelNames = {"id"};
            return image;
        }
        case Aov::Coverage: {
            Image image(width, height, 1);
            image.channelNames = {"A"};
            return image;
        }
    }
    return {};
}

// The shutter of the frame at `time` in seconds, sampled at settings.motionSteps times.
ShutterSamples shutterSamples(double time, const RenderSettings& settings) {
    if (!settings.shutter.isOpen()) return {};
    const double secondsPerFrame = 1.0 / settings.framesPerSecond;
    return {time + settings.shutter.open * secondsPerFrame, time + settings.shutter.close * secondsPerFrame,
            settings.motionSteps};
}

// The request's region, the whole image if it is empty; throws if it leaves the image.
PixelRect renderRegion(const RenderRequest& request) {
    const int width = request.settings.width, height = request.settings.height;
    if (request.region.empty()) return {0, 0, width, height};
    const PixelRect& r = request.region;
    if (r.x < 0 || r.y < 0 || r.x > width - r.width || r.y > height - r.height)
        throw Error("the region " + std::to_string(r.width) + "x" + std::to_string(r.height) + " at (" + std::to_string(r.x) +
                    ", " + std::to_string(r.y) + ") is not inside the " + std::to_string(width) + "x" +
                    std::to_string(height) + " image");
    return r;
}

void checkSums(const SampleSums& sums, const PixelRect& region, std::int64_t firstSample) {
    const std::size_t pixels = std::size_t(region.width) * std::size_t(region.height);
    if (sums.width != region.width || sums.height != region.height || sums.radiance.size() != 3 * pixels ||
        sums.kept.size() != pixels || sums.covered.size() != pixels)
        throw Error("the sample sums are not of the rendered region's size");
    if (sums.samples != firstSample)
        throw Error("the sample sums hold " + std::to_string(sums.samples) + " samples per pixel, but the render starts at sample " +
                    std::to_string(firstSample));
}

}  // namespace

SampleSums::SampleSums(int w, int h)
    : width(w), height(h), radiance(std::size_t(w) * std::size_t(h) * 3, 0.0), kept(std::size_t(w) * std::size_t(h), 0),
      covered(std::size_t(w) * std::size_t(h), 0) {
    checkImageSize(w, h);
}

struct Renderer::State {
    const Scene& scene;
    const Registry& registry;
    BasicHostServices services;
    std::shared_ptr<Accelerator> accelerator;
    RenderObjectChoice acceleratorChoice;
    std::shared_ptr<Integrator> integrator;
    RenderObjectChoice integratorChoice;
    // The accelerator keeps pointers into the evaluated scene, so it lives here until the
    // next frame replaces both; both are kept for renders of the same time, camera and shutter (the
    // passes of a progressive view).
    EvaluatedScene evaluated;
    struct BuiltFor {
        double time;
        std::string camera;
        Shutter shutter;
        int motionSteps;
        bool operator==(const BuiltFor&) const = default;
    };
    std::optional<BuiltFor> builtFor;

    State(const Scene& s, const Registry& r) : scene(s), registry(r), services(r) {}
};

Renderer::Renderer(const Scene& scene, const Registry& registry) : state_(std::make_unique<State>(scene, registry)) {}
Renderer::~Renderer() = default;

RenderResult Renderer::render(const RenderRequest& request) {
    const RenderSettings& settings = request.settings;
    checkImageSize(settings.width, settings.height);
    if (settings.samplesPerPixel < 1) throw Error("samples per pixel must be at least 1");
    if (!(settings.filterRadius > 0.0f)) throw Error("filter radius must be > 0");
    if (settings.shutter.close < settings.shutter.open) throw Error("the shutter must close after it opens");
    if (settings.motionSteps < 2) throw Error("motion steps must be at least 2");
    const PixelRect region = renderRegion(request);
    SampleSums* const sums = request.sums;
    if (sums) checkSums(*sums, region, request.firstSample);

    State& state = *state_;
    if (!state.integrator || !sameChoice(state.integratorChoice, settings.integrator)) {
        state.integrator = std::static_pointer_cast<Integrator>(
            createChosen(state.registry, state.services, Category::Integrator, settings.integrator, "render.integrator"));
        state.integratorChoice = settings.integrator;
    }
    if (!state.accelerator || !sameChoice(state.acceleratorChoice, settings.accelerator)) {
        state.accelerator = std::static_pointer_cast<Accelerator>(createChosen(
            state.registry, state.services, Category::Accelerator, settings.accelerator, "render.accelerator"));
        state.acceleratorChoice = settings.accelerator;
        state.builtFor.reset();
    }

    // The scene is immutable and its evaluation deterministic: the same time, camera and
    // shutter give the same evaluated scene, so its accelerator is kept.
    const State::BuiltFor wanted{request.time, settings.camera, settings.shutter, settings.motionSteps};
    const bool rebuild = state.builtFor != wanted;
    if (rebuild) {
        state.builtFor.reset();  // until the build below has succeeded
        state.evaluated = state.scene.evaluate(request.time, settings.camera, shutterSamples(request.time, settings));
        state.accelerator->build(state.evaluated);
        state.builtFor = wanted;
    }
    const EvaluatedScene& scene = state.evaluated;

    const int width = settings.width, height = settings.height;
    const float aspect = float(width) / float(height);
    const Camera& camera = request.camera ? *request.camera : *scene.camera;
    const glm::mat4 worldFromCamera = request.camera ? request.worldFromCamera : scene.worldFromCamera;
    const glm::mat3 cameraLinear(worldFromCamera);
    // Cameras give unit directions; only a scaled or sheared camera node needs renormalizing.
    const bool cameraKeepsLengths = [&] {
        const glm::mat3 gram = glm::transpose(cameraLinear) * cameraLinear;
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r)
                if (std::abs(gram[c][r] - (c == r ? 1.0f : 0.0f)) > 1e-6f) return false;
        return true;
    }();

    RenderContext context;
    context.scene = &scene;
    context.accelerator = state.accelerator.get();
    context.imageHeight = height;
    context.pixelSpreadAngle = camera.pixelSpreadAngle(width, height);

    RenderResult result;
    result.color = Image(region.width, region.height, 3);
    result.color.channelNames = {"R", "G", "B"};
    if (request.mask) {
        result.mask = Image(region.width, region.height, 1);
        result.mask.channelNames = {"A"};
    }
    auto aovImage = [&](Aov aov) -> Image* {
        for (auto& [kind, image] : result.aovs)
            if (kind == aov) return &image;
        return nullptr;
    };
    for (Aov aov : request.aovs)
        if (!aovImage(aov)) result.aovs.emplace_back(aov, makeAovImage(aov, region.width, region.height));
    Image* depthImage = aovImage(Aov::Depth);
    Image* normalImage = aovImage(Aov::Normal);
    Image* albedoImage = aovImage(Aov::Albedo);
    Image* idImage = aovImage(Aov::ObjectId);
    Image* coverageImage = aovImage(Aov::Coverage);
    const bool needCentreRay = request.mask || depthImage || normalImage || albedoImage || idImage;

    const FilterSampler filter(settings.filter, settings.filterRadius);
    const Integrator& integrator = *state.integrator;
    const Accelerator& accelerator = *state.accelerator;

    const bool cameraInWorld = worldFromCamera == glm::mat4(1.0f);  // not attached to a node
    const glm::vec2 inverseSize(1.0f / float(width), 1.0f / float(height));
    auto cameraRay = [&](glm::vec2 filmPixels, glm::vec2 lens, float shutterTime) {
        Ray ray = camera.generateRay({filmPixels * inverseSize, lens}, aspect);
        if (!cameraInWorld) {
            ray.origin = glm::vec3(worldFromCamera * glm::vec4(ray.origin, 1.0f));
            ray.direction = cameraLinear * ray.direction;
            if (!cameraKeepsLengths) ray.direction = glm::normalize(ray.direction);
        }
        ray.time = shutterTime;
        return ray;
    };
    const bool blurs = scene.shutter.blurs();

    // Samples per pixel a pixel's mean and coverage are over: the sums' and this render's.
    const std::int64_t totalSamples = (sums ? sums->samples : 0) + settings.samplesPerPixel;
    const int tilesX = (region.width + kTileSize - 1) / kTileSize, tilesY = (region.height + kTileSize - 1) / kTileSize;
    const int tileCount = tilesX * tilesY;
    std::atomic<int> tilesDone{0};
    std::atomic<std::uint64_t> discarded{0};
    std::atomic<bool> cancelled{false};
    std::mutex progressMutex;

    // Polled before each round of samples of a tile, so that Ctrl-C is felt within a fraction
    // of a second even at thousands of samples per pixel.
    auto cancelRequested = [&] {
        if (!request.cancel || !request.cancel->load(std::memory_order_relaxed)) return false;
        cancelled = true;
        return true;
    };
    auto renderTile = [&](int tile) {
        if (cancelRequested()) return;
        // Pixels are in whole-image coordinates, so that their seeds and camera rays are those
        // of a whole render; the result's images are indexed from the region's corner.
        const int x0 = region.x + (tile % tilesX) * kTileSize, y0 = region.y + (tile / tilesX) * kTileSize;
        const int x1 = std::min(x0 + kTileSize, region.x + region.width), y1 = std::min(y0 + kTileSize, region.y + region.height);
        const int tileWidth = x1 - x0;
        const std::size_t pixels = std::size_t(tileWidth) * std::size_t(y1 - y0);
        auto imageIndex = [&](std::size_t p) {
            return std::size_t(y0 - region.y + int(p) / tileWidth) * std::size_t(region.width) + std::size_t(x0 - region.x + int(p) % tileWidth);
        };
        std::vector<glm::dvec3> sum(pixels, glm::dvec3(0.0));
        std::vector<std::uint32_t> kept(pixels, 0), covered(pixels, 0);
        std::vector<std::uint64_t> seeds(pixels);
        for (std::size_t p = 0; p < pixels; ++p) {
            seeds[p] = pixelSeed(x0 + int(p) % tileWidth, y0 + int(p) / tileWidth, request.time, request.seed);
            if (!sums) continue;
            const std::size_t index = imageIndex(p);
            sum[p] = glm::dvec3(sums->radiance[3 * index], sums->radiance[3 * index + 1], sums->radiance[3 * index + 2]);
            kept[p] = sums->kept[index];
            covered[p] = sums->covered[index];
        }
        // One round per sample index: the camera rays of every pixel of the tile go to the
        // integrator as one batch (Integrator::radianceBatch). Each pixel still sums its
        // samples in sample order, so the image is the one a pixel-by-pixel loop gives.
        std::vector<Ray> rays(pixels);
        std::vector<Rng> rngs;
        rngs.reserve(pixels);
        std::vector<glm::vec3> radiance(pixels);
        std::vector<Hit> coverageHits(coverageImage ? pixels : 0);
        std::uint64_t tileDiscarded = 0;
        for (int s = 0; s < settings.samplesPerPixel; ++s) {
            if (cancelRequested()) return;
            rngs.clear();
            for (std::size_t p = 0; p < pixels; ++p) {
                const glm::vec2 centre(float(x0 + int(p) % tileWidth) + 0.5f, float(y0 + int(p) / tileWidth) + 0.5f);
                // One stream per sample index: samples [a, b) are the same whether
                // rendered at once or in passes (progressive rendering).
                Rng& rng = rngs.emplace_back(seeds[p], std::uint64_t(request.firstSample) + std::uint64_t(s));
                const glm::vec2 offset(filter.sample(rng.next1D()), filter.sample(rng.next1D()));
                const glm::vec2 lens = rng.next2D();
                // Drawn only while the shutter is open, so that a closed one leaves every
                // other random number, and so the image, as it was.
                const float shutterTime = blurs ? rng.next1D() : 0.0f;
                rays[p] = cameraRay(centre + offset, lens, shutterTime);
            }
            if (coverageImage) {
                accelerator.intersectBatch(rays, coverageHits);
                for (std::size_t p = 0; p < pixels; ++p) covered[p] += coverageHits[p].t != kInfinity ? 1 : 0;
            }
            integrator.radianceBatch(rays, context, rngs, radiance);
            for (std::size_t p = 0; p < pixels; ++p) {
                // One NaN or infinity would ruin the pixel: drop the sample and count it.
                if (!std::isfinite(radiance[p].x) || !std::isfinite(radiance[p].y) || !std::isfinite(radiance[p].z)) {
                    ++tileDiscarded;
                    continue;
                }
                sum[p] += glm::dvec3(radiance[p]);
                ++kept[p];
            }
        }
        for (std::size_t p = 0; p < pixels; ++p) {
            const int x = x0 + int(p) % tileWidth, y = y0 + int(p) / tileWidth;
            const int ix = x - region.x, iy = y - region.y;
            if (sums) {
                const std::size_t index = imageIndex(p);
                sums->radiance[3 * index] = sum[p].x, sums->radiance[3 * index + 1] = sum[p].y, sums->radiance[3 * index + 2] = sum[p].z;
                sums->kept[index] = kept[p];
                sums->covered[index] = covered[p];
            }
            float* color = result.color.at(ix, iy);
            const glm::dvec3 mean = kept[p] > 0 ? sum[p] * (1.0 / double(kept[p])) : glm::dvec3(0.0);
            color[0] = float(mean.x), color[1] = float(mean.y), color[2] = float(mean.z);
            if (coverageImage) coverageImage->at(ix, iy)[0] = float(covered[p]) / float(totalSamples);

            if (!needCentreRay) continue;
            // The middle of the shutter: the AOVs of one ray show where things are on average.
            const Ray ray = cameraRay(glm::vec2(x + 0.5f, y + 0.5f), glm::vec2(0.5f), blurs ? 0.5f : 0.0f);
            Hit hit;
            const bool isHit = accelerator.intersect(ray, hit);
            if (request.mask) result.mask.at(ix, iy)[0] = isHit ? 1.0f : 0.0f;
            if (!isHit) {
                if (depthImage) depthImage->at(ix, iy)[0] = kInfinity;
                continue;
            }
            const SurfaceInteraction si = context.interaction(ray, hit);
            if (depthImage) depthImage->at(ix, iy)[0] = hit.t;
            if (normalImage) {
                float* n = normalImage->at(ix, iy);
                n[0] = si.shadingNormal.x, n[1] = si.shadingNormal.y, n[2] = si.shadingNormal.z;
            }
            if (albedoImage) {
                const glm::vec3 albedo = si.material->albedo(si);
                float* a = albedoImage->at(ix, iy);
                a[0] = albedo.r, a[1] = albedo.g, a[2] = albedo.b;
            }
            if (idImage) idImage->at(ix, iy)[0] = float(si.objectId);
        }
        discarded += tileDiscarded;
        const int done = ++tilesDone;
        if (request.progress) {
            std::lock_guard lock(progressMutex);
            request.progress(done, tileCount);
        }
    };

    const auto start = std::chrono::steady_clock::now();
    auto renderAllTiles = [&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, tileCount, 1), [&](const tbb::blocked_range<int>& range) {
            for (int tile = range.begin(); tile != range.end(); ++tile) renderTile(tile);
        });
    };
    if (request.threads > 0) {
        tbb::task_arena arena(request.threads);
        arena.execute(renderAllTiles);
    } else {
        renderAllTiles();
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.accelerator = state.accelerator->stats();
    result.acceleratorBuilt = rebuild;
    result.discardedSamples = discarded.load();
    if (sums) {
        sums->samples = totalSamples;
        sums->discarded += result.discardedSamples;
    }
    result.cancelled = cancelled.load();
    return result;
}

}  // namespace engine

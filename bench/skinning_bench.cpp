// The character runtime's per-frame costs on one core (Google Benchmark):
//
// - Linear blend skinning, 4 influences, positions and normals: the character plugin's
//   SkinningJob against a plain scalar loop over the same data in the same run (each
//   influence's matrix applied to the vertex and summed, normals through per-joint inverse
//   transposes computed once per frame, outside the loop). Vertices get 4 distinct joints of a
//   64-joint palette with random weights summing to 1. Dual-quaternion skinning of the same data.
// - Sampling and local-to-model of a 60-joint skeleton (a clip of 31 linear keys on every
//   joint's rotation and the root's translation): microseconds per character.
// - The Fox (tests/character/data) evaluated through the plugin, as a renderer does each frame,
//   and given to Embree: refitted (the character's topology id) against rebuilt (the same
//   triangles as a new shape each frame).
//
//   build/bin/skinning_bench [--benchmark_filter=1000000]
//
// It prints sampling_local_to_model_us=<per character>, skinned_refit_vs_rebuild_speedup=<x>
// and, last, skinning_vs_scalar_ratio=<job vertices/s / scalar vertices/s at 1M vertices>.

#include <animation_jobs.h>

#include <engine/accelerator.h>
#include <engine/geometry.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/registry.h>
#include <engine/scene.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

namespace {

constexpr std::size_t kJoints = 64;

struct SkinningData {
    std::vector<glm::mat4> skinning;
    std::vector<glm::mat3> normalMatrices;  // inverse transposes, for the scalar loop
    std::vector<glm::u16vec4> joints;
    std::vector<glm::vec4> weights;
    std::vector<glm::vec3> positions, normals, outPositions, outNormals;

    explicit SkinningData(std::size_t vertices) {
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> unit(-1.0f, 1.0f), positive(0.05f, 1.0f);
        for (std::size_t k = 0; k < kJoints; ++k) {
            const glm::quat q = glm::normalize(glm::quat(unit(rng), unit(rng), unit(rng), unit(rng)));
            glm::mat4 m = glm::mat4_cast(q);
            m[3] = glm::vec4(unit(rng), unit(rng), unit(rng), 1.0f);
            skinning.push_back(m);
            normalMatrices.push_back(glm::transpose(glm::inverse(glm::mat3(m))));
        }
        for (std::size_t v = 0; v < vertices; ++v) {
            const auto first = std::uint16_t(rng() % kJoints);
            joints.push_back({first, (first + 1) % kJoints, (first + 7) % kJoints, (first + 13) % kJoints});
            glm::vec4 w(positive(rng), positive(rng), positive(rng), positive(rng));
            weights.push_back(w / (w.x + w.y + w.z + w.w));
            positions.push_back({unit(rng), unit(rng), unit(rng)});
            normals.push_back(glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + glm::vec3(0.0f, 0.0f, 2.0f)));
        }
        outPositions.resize(vertices);
        outNormals.resize(vertices);
    }
};

SkinningData& data(std::size_t vertices) {
    static std::map<std::size_t, SkinningData> cache;
    return cache.try_emplace(vertices, vertices).first->second;
}

void skinningJob(benchmark::State& state) {
    SkinningData& d = data(std::size_t(state.range(0)));
    const character::SkinningJob job{d.skinning, d.joints, d.weights, d.positions, d.normals, d.outPositions, d.outNormals};
    for (auto _ : state) {
        job.run();
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void scalarLoop(benchmark::State& state) {
    SkinningData& d = data(std::size_t(state.range(0)));
    for (auto _ : state) {
        for (std::size_t v = 0; v < d.positions.size(); ++v) {
            glm::vec3 p(0.0f), n(0.0f);
            for (int i = 0; i < 4; ++i) {
                const std::uint16_t joint = d.joints[v][i];
                const float w = d.weights[v][i];
                p += w * glm::vec3(d.skinning[joint] * glm::vec4(d.positions[v], 1.0f));
                n += w * (d.normalMatrices[joint] * d.normals[v]);
            }
            d.outPositions[v] = p;
            d.outNormals[v] = glm::normalize(n);
        }
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void dualQuaternionJob(benchmark::State& state) {
    SkinningData& d = data(std::size_t(state.range(0)));
    std::vector<character::DualQuaternion> rigid(d.skinning.size());
    std::vector<glm::mat3> stretch(d.skinning.size());
    const character::DualQuaternionPaletteJob palette{d.skinning, rigid, stretch};
    const character::DualQuaternionSkinningJob job{rigid, stretch, d.joints, d.weights, d.positions, d.normals, d.outPositions, d.outNormals};
    for (auto _ : state) {
        palette.run();
        job.run();
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(skinningJob)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(scalarLoop)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(dualQuaternionJob)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// A skeleton of `joints` joints, each parented to a random earlier one, and a one-second clip
// of 31 linear keys on every rotation and on the root's translation.
struct AnimatedSkeleton {
    character::Skeleton skeleton;
    character::Clip clip;

    explicit AnimatedSkeleton(std::size_t joints) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
        constexpr std::uint32_t kKeys = 31;
        for (std::uint32_t k = 0; k < kKeys; ++k) clip.times.push_back(float(k) / float(kKeys - 1));
        clip.name = "bench";
        clip.end = 1.0f;
        for (std::size_t j = 0; j < joints; ++j) {
            skeleton.names.push_back("joint " + std::to_string(j));
            skeleton.parents.push_back(j == 0 ? -1 : int(rng() % j));
            skeleton.rest.push_back({glm::vec3(unit(rng), unit(rng), unit(rng)), glm::quat(1.0f, 0.0f, 0.0f, 0.0f), glm::vec3(1.0f)});
            for (auto target : {character::ChannelTarget::Rotation, character::ChannelTarget::Translation}) {
                if (target == character::ChannelTarget::Translation && j > 0) continue;
                clip.channels.push_back({std::uint32_t(j), target, character::Interpolation::Linear, 0, kKeys, std::uint32_t(clip.values.size())});
                for (std::uint32_t k = 0; k < kKeys; ++k) {
                    const glm::quat q = glm::normalize(glm::quat(4.0f, unit(rng), unit(rng), unit(rng)));
                    clip.values.push_back(target == character::ChannelTarget::Rotation ? glm::vec4(q.x, q.y, q.z, q.w)
                                                                                       : glm::vec4(unit(rng), unit(rng), unit(rng), 0.0f));
                }
            }
        }
    }
};

void samplingLocalToModel(benchmark::State& state) {
    const AnimatedSkeleton animated(std::size_t(state.range(0)));
    std::vector<character::JointTransform> locals(animated.skeleton.size());
    std::vector<glm::mat4> models(animated.skeleton.size());
    float time = 0.0f;
    for (auto _ : state) {
        // A new time every frame, as a 60 Hz animation plays.
        time = std::fmod(time + 1.0f / 60.0f, 1.0f);
        character::SamplingJob{&animated.clip, time, animated.skeleton.rest, locals}.run();
        character::LocalToModelJob{&animated.skeleton, locals, glm::mat4(1.0f), models}.run();
        benchmark::DoNotOptimize(models.data());
        benchmark::ClobberMemory();
    }
}

BENCHMARK(samplingLocalToModel)->Arg(60)->Unit(benchmark::kMicrosecond);

// The Fox through the character plugin, its evaluation and the Embree accelerator.
struct FoxScene {
    engine::Registry registry;
    engine::PluginHost host{registry};
    std::shared_ptr<engine::Geometry> fox;
    std::shared_ptr<engine::Accelerator> embree;

    FoxScene() {
        engine::registerBuiltinTypes(registry);
        if (const engine::LoadResult loaded = host.load(CHARACTER_PLUGIN); !loaded.ok()) throw engine::Error(loaded.message);
        engine::BasicHostServices services(registry);
        const engine::Properties geometry(engine::parseJson(R"({"type": "character", "file": "Fox/Fox.glb", "animation": "Run"})", "bench.json"),
                                          "fox", CHARACTER_TEST_DATA);
        fox = std::static_pointer_cast<engine::Geometry>(registry.create(engine::Category::Geometry, geometry, services));
        embree = std::static_pointer_cast<engine::Accelerator>(registry.create(
            engine::Category::Accelerator, "embree", engine::Properties(engine::Value::makeObject(), "accelerator", {}), services));
    }
};

// One frame: the Fox evaluated at a new time and its triangles copied into a shape, with the
// character's topology id (refit) or without one (rebuild), then the accelerator built.
void foxFrames(benchmark::State& state, bool refit) {
    FoxScene scene;
    engine::EvaluatedScene evaluated;  // the accelerator keeps pointers into it until its next build
    double time = 0.0;
    std::size_t refits = 0;
    for (auto _ : state) {
        time += 1.0 / 30.0;
        const std::shared_ptr<const engine::Shape> skinned = scene.fox->evaluate(time);
        engine::Instance instance;
        instance.shape = std::make_shared<engine::MeshShape>(*skinned->triangles(), refit ? skinned->topologyId() : 0);
        evaluated.instances.assign(1, instance);
        evaluated.bounds = instance.shape->bounds();
        scene.embree->build(evaluated);
        refits += scene.embree->stats().deformingRefitted;
    }
    // Every frame after the first refits, or none does.
    if (refits != (refit ? std::size_t(state.iterations()) - 1 : 0)) state.SkipWithError("the accelerator did not refit as expected");
}

// Embree builds on every core: CPU time of the whole process, so that its threads count.
BENCHMARK_CAPTURE(foxFrames, Refit, true)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(foxFrames, Rebuild, false)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();

// Prints the usual table and keeps each benchmark's vertices per second and CPU time per
// iteration (in the benchmark's unit) for the figures: of its run, or with
// --benchmark_repetitions the median of its runs.
class RateReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& run : runs) {
            const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
            if (run.run_type != Run::RT_Iteration && !median) continue;
            const std::string name = run.run_name.str();
            if (!median && medians.count(name)) continue;
            if (median) medians.insert(name);
            if (const auto rate = run.counters.find("items_per_second"); rate != run.counters.end()) rates[name] = rate->second.value;
            times[name] = run.GetAdjustedCPUTime();
        }
    }
    std::map<std::string, double> rates, times;
    std::set<std::string> medians;
};

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    RateReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    for (const char* size : {"100000", "1000000"}) {
        const auto job = reporter.rates.find(std::string("skinningJob/") + size);
        const auto scalar = reporter.rates.find(std::string("scalarLoop/") + size);
        const auto dual = reporter.rates.find(std::string("dualQuaternionJob/") + size);
        if (job == reporter.rates.end() || scalar == reporter.rates.end()) continue;
        std::printf("%s vertices: SkinningJob %.1f M vertices/s, scalar loop %.1f M vertices/s", size, job->second * 1e-6, scalar->second * 1e-6);
        if (dual != reporter.rates.end()) std::printf(", dual quaternions %.1f M vertices/s", dual->second * 1e-6);
        std::printf("\n");
    }
    if (const auto sampling = reporter.times.find("samplingLocalToModel/60"); sampling != reporter.times.end())
        std::printf("sampling_local_to_model_us=%.3f\n", sampling->second);
    const auto refit = reporter.times.find("foxFrames/Refit/process_time"), rebuild = reporter.times.find("foxFrames/Rebuild/process_time");
    if (refit != reporter.times.end() && rebuild != reporter.times.end()) {
        std::printf("Fox (1728 vertices) per frame, evaluation and accelerator: refit %.1f us, rebuild %.1f us\n", refit->second, rebuild->second);
        std::printf("skinned_refit_vs_rebuild_speedup=%.2f\n", rebuild->second / refit->second);
    }
    const auto job = reporter.rates.find("skinningJob/1000000"), scalar = reporter.rates.find("scalarLoop/1000000");
    if (job != reporter.rates.end() && scalar != reporter.rates.end())
        std::printf("skinning_vs_scalar_ratio=%.2f\n", job->second / scalar->second);
    return 0;
}

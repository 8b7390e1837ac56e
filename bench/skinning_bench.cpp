// Linear blend skinning, 4 influences, positions and normals, on one core (Google Benchmark):
// the character plugin's SkinningJob against a plain scalar loop over the same data in the
// same run (each influence's matrix applied to the vertex and summed, normals through
// per-joint inverse transposes computed once per frame, outside the loop).
//
//   build/bin/skinning_bench [--benchmark_filter=1000000]
//
// Vertices get 4 distinct joints of a 64-joint palette with random weights summing to 1. The
// last line is skinning_vs_scalar_ratio=<job vertices/s / scalar vertices/s at 1M vertices>.

#include <animation_jobs.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>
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

BENCHMARK(skinningJob)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(scalarLoop)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// Prints the usual table and keeps each run's vertices per second for the ratio.
class RateReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& run : runs)
            if (const auto rate = run.counters.find("items_per_second"); rate != run.counters.end())
                rates[run.benchmark_name()] = rate->second.value;
    }
    std::map<std::string, double> rates;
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
        if (job == reporter.rates.end() || scalar == reporter.rates.end()) continue;
        std::printf("%s vertices: SkinningJob %.1f M vertices/s, scalar loop %.1f M vertices/s\n", size, job->second * 1e-6,
                    scalar->second * 1e-6);
    }
    const auto job = reporter.rates.find("skinningJob/1000000"), scalar = reporter.rates.find("scalarLoop/1000000");
    if (job != reporter.rates.end() && scalar != reporter.rates.end())
        std::printf("skinning_vs_scalar_ratio=%.2f\n", job->second / scalar->second);
    return 0;
}

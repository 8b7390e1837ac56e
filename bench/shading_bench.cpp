// Per-call costs of the shading building blocks, with Google Benchmark:
//
//   build/bin/shading_bench [--benchmark_filter=Glossy]
//
// Each material is created through the registry as a scene file would create it, and
// sampled and evaluated at fixed random directions, so the figures are comparable between
// builds.

#include <engine/document.h>
#include <engine/integrator.h>
#include <engine/material.h>
#include <engine/registry.h>

#include <benchmark/benchmark.h>

#include <vector>

namespace {

std::shared_ptr<engine::Material> makeMaterial(const char* json) {
    static engine::Registry registry = [] {
        engine::Registry r;
        engine::registerBuiltinTypes(r);
        return r;
    }();
    engine::BasicHostServices services(registry);
    const engine::Properties properties(engine::parseJson(json, "bench.json"), "material", {});
    return std::static_pointer_cast<engine::Material>(registry.create(engine::Category::Material, properties, services));
}

engine::SurfaceInteraction surface() {
    engine::SurfaceInteraction si;
    si.geometricNormal = si.shadingNormal = {0.0f, 0.0f, 1.0f};
    return si;
}

std::vector<glm::vec3> directionsAbove(int count) {
    engine::Rng rng(7);
    std::vector<glm::vec3> directions;
    while (int(directions.size()) < count) {
        const glm::vec3 d(2.0f * rng.next1D() - 1.0f, 2.0f * rng.next1D() - 1.0f, rng.next1D());
        if (glm::dot(d, d) > 1e-4f && glm::dot(d, d) <= 1.0f) directions.push_back(glm::normalize(d));
    }
    return directions;
}

void sampleMaterial(benchmark::State& state, const char* json) {
    const auto material = makeMaterial(json);
    const engine::SurfaceInteraction si = surface();
    const std::vector<glm::vec3> wo = directionsAbove(1024);
    engine::Rng rng(11);
    std::size_t i = 0;
    for (auto _ : state) {
        const auto sample = material->sample(si, wo[i++ & 1023], rng.next2D(), rng.next1D());
        benchmark::DoNotOptimize(sample);
    }
    state.SetItemsProcessed(state.iterations());
}

void evaluateMaterial(benchmark::State& state, const char* json) {
    const auto material = makeMaterial(json);
    const engine::SurfaceInteraction si = surface();
    const std::vector<glm::vec3> directions = directionsAbove(1024);
    std::size_t i = 0;
    for (auto _ : state) {
        const glm::vec3& wo = directions[i & 1023];
        const glm::vec3& wi = directions[(i * 7 + 3) & 1023];
        ++i;
        benchmark::DoNotOptimize(material->eval(si, wo, wi));
        benchmark::DoNotOptimize(material->pdf(si, wo, wi));
    }
    state.SetItemsProcessed(state.iterations());
}

constexpr const char* kDiffuse = R"({"type": "diffuse", "albedo": 0.7})";
constexpr const char* kGlossy = R"({"type": "glossy", "albedo": 0.5, "specular": 0.04, "roughness": 0.3})";
constexpr const char* kGlass = R"({"type": "dielectric", "ior": 1.5})";

BENCHMARK_CAPTURE(sampleMaterial, Diffuse, kDiffuse);
BENCHMARK_CAPTURE(sampleMaterial, Glossy, kGlossy);
BENCHMARK_CAPTURE(sampleMaterial, Glass, kGlass);
BENCHMARK_CAPTURE(evaluateMaterial, Diffuse, kDiffuse);
BENCHMARK_CAPTURE(evaluateMaterial, Glossy, kGlossy);

void parseScene(benchmark::State& state) {
    std::string json = R"({"version": 1, "nodes": [)";
    for (int i = 0; i < 1000; ++i)
        json += std::string(i ? "," : "") + R"({"name": "n)" + std::to_string(i) +
                R"(", "translate": [1.5, 2.25, -3], "rotate": [0, 45, 0], "scale": 2})";
    json += "]}";
    for (auto _ : state) benchmark::DoNotOptimize(engine::parseJson(json, "bench.json"));
    state.SetBytesProcessed(state.iterations() * std::int64_t(json.size()));
}
BENCHMARK(parseScene);

}  // namespace

BENCHMARK_MAIN();

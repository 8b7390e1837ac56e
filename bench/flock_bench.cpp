// Flock simulation speed: the time of one step per boid, one thread, with Google Benchmark:
//
//   build/bin/flock_bench [--benchmark_filter=Flock/10000]
//
// N boids (1,000, 10,000 and 100,000) start in a box sized for a constant density (about
// 4 boids per cubic metre) and fly with every behaviour on: separation, alignment and
// cohesion through the neighbour grid, a four-waypoint path (goal weight 0.3), and the
// avoidance of a sphere and the ground plane. Each iteration steps 30 times at 60 steps per
// second, after 30 steps to let the flock form. Counters: `step_ms` (wall time of one step),
// `ns_per_boid_step` and `neighbours` (the mean number of boids each perceives at the end);
// Google Benchmark's CPU column is the processor time of the 30 steps.
// The last line is flock_10000_step_ms=<x>.

#include "flock.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

namespace {

physics::FlockSettings benchFlock(int count) {
    physics::FlockSettings s;
    s.count = count;
    const float half = 0.5f * std::cbrt(float(count) / 4.0f);  // 4 boids per cubic metre
    s.extent = {half, 0.5f * half, half};
    s.center = {0.0f, half + 1.0f, 0.0f};
    s.path = {{2 * half, half, 0}, {0, half, 2 * half}, {-2 * half, half, 0}, {0, half, -2 * half}};
    s.pathRadius = 0.25f * half;
    s.goal = 0.3f;  // a migratory urge: at full weight every boid makes for one point and the flock packs tight
    s.colliders.add(physics::PlaneCollider{glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    s.colliders.add(physics::SphereCollider{glm::vec3(0.0f, half, 0.0f), 0.3f * half});
    return s;
}

double stepMilliseconds10000 = 0.0;

void Flock(benchmark::State& benchmarkState) {
    const int count = int(benchmarkState.range(0));
    const physics::FlockSimulation flock(benchFlock(count));
    std::unique_ptr<engine::SimulationState> state = flock.initialState();
    engine::StepContext context;
    context.threads = 1;
    context.timeStep = flock.timeStep();
    auto advance = [&](int steps) {
        for (int i = 0; i < steps; ++i) {
            context.time = double(context.stepIndex) * context.timeStep;
            flock.step(*state, context);
            ++context.stepIndex;
        }
    };
    advance(30);
    double wall = 0.0;
    int steps = 0;
    for (auto _ : benchmarkState) {
        const auto start = std::chrono::steady_clock::now();
        advance(30);
        wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        steps += 30;
    }
    const double stepMs = 1e3 * wall / steps;
    benchmarkState.counters["step_ms"] = stepMs;
    benchmarkState.counters["ns_per_boid_step"] = 1e6 * stepMs / count;
    // How much neighbour work a step did: the boids each one perceives, on average.
    const auto& boids = static_cast<const physics::FlockState&>(*state);
    physics::NeighbourGrid grid;
    grid.build(boids.positions, flock.settings().neighbourRadius);
    std::size_t perceived = 0;
    for (const glm::vec3& p : boids.positions) grid.forEachWithin(p, flock.settings().neighbourRadius, [&](std::uint32_t) { ++perceived; });
    benchmarkState.counters["neighbours"] = double(perceived) / count - 1.0;
    if (count == 10000) stepMilliseconds10000 = stepMs;
}

BENCHMARK(Flock)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::printf("flock_10000_step_ms=%.3f\n", stepMilliseconds10000);
    return 0;
}

// Cloth simulation speed: simulated seconds per wall second, one thread, with Google Benchmark:
//
//   build/bin/cloth_bench [--benchmark_filter=Cloth/64]
//
// A sheet of N x N vertices (1 m x 1 m, 0.2 kg, the plugin's default springs) hangs from two
// corners in a gusting wind, stepped at 60 steps per second and Provot's strain limit at 2%:
// `Cloth` with symplectic Euler and the fewest substeps its stability bound allows,
// `ClothImplicit` with implicit Euler (conjugate gradients at the plugin's default tolerance
// and cap) and one substep per step. Each benchmark iteration simulates
// half a second after a settling quarter second; the counters are `realtime_factor`
// (simulated seconds per wall second), `realtime_factor_cpu` (per second of processor time),
// `substeps` and `max_strain` (the largest structural strain at the end, which the strain
// limit holds at 0.02). N is 64, 128 and 256. The last two lines are
// cloth_64_implicit_realtime_factor=<x> and cloth_64_realtime_factor=<x> (symplectic Euler).

#include "cloth.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>

namespace {

physics::ClothSettings benchSheet(int n, physics::Integrator integrator) {
    physics::ClothSettings s;
    s.resolution = {n, n};
    s.plane = physics::ClothSettings::Plane::XY;
    s.pinned = {{0, n - 1}, {n - 1, n - 1}};
    s.wind = {0.0f, 0.0f, 4.0f};
    s.gust = 0.5f;
    s.timeStep = 1.0 / 60.0;
    s.strainLimit = 0.02f;
    s.integrator = integrator;
    if (integrator == physics::Integrator::ImplicitEuler) {
        s.substeps = 1;
        return s;
    }
    // The fewest substeps the symplectic Euler bound allows for these springs and masses
    // (read from a sheet with far more, which the bound accepts).
    s.substeps = 1000000;
    const double bound = physics::ClothSimulation(s).system().stableStep(s.integrator, s.damping);
    s.substeps = int(std::ceil(s.timeStep / bound));
    return s;
}

double realtimeFactor64 = 0.0, implicitRealtimeFactor64 = 0.0;

void simulateSheet(benchmark::State& benchmarkState, physics::Integrator integrator) {
    const int n = int(benchmarkState.range(0));
    const physics::ClothSimulation cloth(benchSheet(n, integrator));
    std::unique_ptr<engine::SimulationState> state = cloth.initialState();
    engine::StepContext context;
    context.threads = 1;
    context.timeStep = cloth.timeStep();
    const int stepsPerSecond = int(std::lround(1.0 / cloth.timeStep()));
    auto advance = [&](int steps) {
        for (int i = 0; i < steps; ++i) {
            context.time = double(context.stepIndex) * context.timeStep;
            cloth.step(*state, context);
            ++context.stepIndex;
        }
    };
    advance(stepsPerSecond / 4);  // settle: the first steps have the largest corrections
    double simulated = 0.0, wall = 0.0, cpu = 0.0;
    for (auto _ : benchmarkState) {
        const auto start = std::chrono::steady_clock::now();
        const std::clock_t cpuStart = std::clock();
        advance(stepsPerSecond / 2);
        wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        cpu += double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
        simulated += 0.5;
    }
    const double factor = simulated / wall;
    benchmarkState.counters["realtime_factor"] = factor;
    // Per second of this process's processor time: what a machine busy with other work
    // disturbs less than the wall clock.
    benchmarkState.counters["realtime_factor_cpu"] = simulated / cpu;
    benchmarkState.counters["substeps"] = cloth.settings().substeps;
    benchmarkState.counters["max_strain"] = cloth.maxStructuralStrain(static_cast<const physics::ClothState&>(*state));
    if (n == 64) (integrator == physics::Integrator::ImplicitEuler ? implicitRealtimeFactor64 : realtimeFactor64) = factor;
}

void Cloth(benchmark::State& state) { simulateSheet(state, physics::Integrator::SymplecticEuler); }
void ClothImplicit(benchmark::State& state) { simulateSheet(state, physics::Integrator::ImplicitEuler); }

BENCHMARK(Cloth)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(ClothImplicit)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::printf("cloth_64_implicit_realtime_factor=%.3f\n", implicitRealtimeFactor64);
    std::printf("cloth_64_realtime_factor=%.3f\n", realtimeFactor64);
    return 0;
}

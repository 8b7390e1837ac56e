// Particle simulation speed: the time of one step per particle, one thread, with Google
// Benchmark:
//
//   build/bin/particle_bench [--benchmark_filter=Particles/1000000]
//
// N particles (10,000, 100,000 and 1,000,000) fill a 3 x 2 x 3 m box above a CSG solid (a
// 2 x 1 x 2 m block with a bowl, a ball of 0.8 m, cut out of its top) and the ground, and
// fall onto them under gravity, drag and curl-noise turbulence, bouncing with restitution and
// friction; every particle's collision test asks the solid's distance bound at least once,
// those that touch it step out along its gradient. The system is full (max_particles N,
// lifetimes of 1 to 3 s born at once, so none dies and none is born while it is timed: the
// step's emission and removal passes still scan every particle). Each iteration steps 10
// times at 60 steps per second after 10 steps of falling. Counters: `step_ms` (wall time of
// one step), `ns_per_particle_step` (wall), `cpu_ns_per_particle_step` (processor time) and
// `touching` (the share of particles within a radius of the solid at the end). The last line
// is particles_1000000_ns_per_particle_step=<x> (wall; 0 if
// that size did not run).

#include "particles.h"

#include <csg/solid.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <memory>

namespace {

std::shared_ptr<const csg::Solid> bowl() {
    auto solid = std::make_shared<csg::Solid>();
    const std::uint32_t block = solid->addLeaf(csg::Primitive::box({2.0, 1.0, 2.0}), csg::Affine::trs({0.0, 0.5, 0.0}, glm::dquat(1.0, 0.0, 0.0, 0.0), glm::dvec3(1.0)));
    const std::uint32_t ball = solid->addLeaf(csg::Primitive::sphere(0.8), csg::Affine::trs({0.0, 1.0, 0.0}, glm::dquat(1.0, 0.0, 0.0, 0.0), glm::dvec3(1.0)));
    solid->finalize(solid->addOperation(csg::Operation::Difference, block, ball));
    return solid;
}

// Born in the box above the bowl.
std::shared_ptr<const csg::Solid> spawnBox() {
    auto solid = std::make_shared<csg::Solid>();
    solid->finalize(solid->addLeaf(csg::Primitive::box({3.0, 2.0, 3.0}), csg::Affine::trs({0.0, 2.1, 0.0}, glm::dquat(1.0, 0.0, 0.0, 0.0), glm::dvec3(1.0))));
    return solid;
}

physics::ParticleSettings benchParticles(int count) {
    physics::ParticleSettings s;
    s.emitter = physics::ParticleSettings::Emitter::Solid;
    s.volume = std::make_shared<physics::VolumeSampler>(spawnBox());
    s.maxParticles = count;
    s.lifetime = 2.0f;
    s.lifetimeJitter = 0.5f;
    s.rate = float(count) / s.lifetime;  // what keeps the system full in the long run
    s.speed = 1.0f;
    s.spread = 180.0f;
    s.drag = 0.5f;
    s.turbulence = physics::CurlNoise(1.0f, 0.5f, s.seed);
    s.colliders.add(physics::PlaneCollider{glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    s.colliders.add(bowl());
    s.radius = 0.01f;
    return s;
}

double nsPerParticleStepMillion = 0.0;

void Particles(benchmark::State& benchmarkState) {
    const int count = int(benchmarkState.range(0));
    const physics::ParticleSettings settings = benchParticles(count);
    const physics::ParticleSimulation particles(settings);
    // Filled in one step by the same emitter at a rate of the whole count per step.
    physics::ParticleSettings filling = settings;
    filling.rate = float(double(count) / settings.timeStep);
    std::unique_ptr<engine::SimulationState> state = particles.initialState();
    engine::StepContext context;
    context.threads = 1;
    context.timeStep = particles.timeStep();
    physics::ParticleSimulation(filling).step(*state, context);
    ++context.stepIndex;
    auto advance = [&](int steps) {
        for (int i = 0; i < steps; ++i) {
            context.time = double(context.stepIndex) * context.timeStep;
            particles.step(*state, context);
            ++context.stepIndex;
        }
    };
    advance(10);
    double wall = 0.0, processor = 0.0;
    int steps = 0;
    for (auto _ : benchmarkState) {
        const auto start = std::chrono::steady_clock::now();
        const std::clock_t startClock = std::clock();
        advance(10);
        processor += double(std::clock() - startClock) / CLOCKS_PER_SEC;
        wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        steps += 10;
    }
    const auto& alive = static_cast<const physics::ParticleState&>(*state);
    const double stepMs = 1e3 * wall / steps;
    benchmarkState.counters["particles"] = double(alive.positions.size());
    benchmarkState.counters["step_ms"] = stepMs;
    benchmarkState.counters["ns_per_particle_step"] = 1e6 * stepMs / double(alive.positions.size());
    benchmarkState.counters["cpu_ns_per_particle_step"] = 1e9 * processor / steps / double(alive.positions.size());
    const auto solid = bowl();
    std::size_t touching = 0;
    for (const glm::vec3& p : alive.positions) touching += solid->distanceBound(glm::dvec3(p)) < 2.0 * settings.radius;
    benchmarkState.counters["touching"] = double(touching) / double(alive.positions.size());
    if (count == 1000000) nsPerParticleStepMillion = 1e6 * stepMs / double(alive.positions.size());
}

BENCHMARK(Particles)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::printf("particles_1000000_ns_per_particle_step=%.1f\n", nsPerParticleStepMillion);
    return 0;
}

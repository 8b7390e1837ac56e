#pragma once

// Stepping a simulation by hand as SimulatedGeometry would (docs/simulation.md), for tests of
// the physics on the plugin's own code.

#include <engine/simulation.h>

#include <memory>

namespace physics_test {

inline engine::StepContext contextFor(const engine::Simulation& simulation, std::int64_t step, int threads = 1) {
    engine::StepContext context;
    context.stepIndex = step;
    context.timeStep = simulation.timeStep();
    context.time = simulation.startTime() + double(step) * simulation.timeStep();
    context.threads = threads;
    return context;
}

// The state after `steps` steps from the initial one.
template <class State>
std::unique_ptr<State> simulate(const engine::Simulation& simulation, int steps, int threads = 1) {
    std::unique_ptr<engine::SimulationState> state = simulation.initialState();
    for (int i = 0; i < steps; ++i) simulation.step(*state, contextFor(simulation, i, threads));
    return std::unique_ptr<State>(static_cast<State*>(state.release()));
}

}  // namespace physics_test

// A test-only simulated geometry: a damped chain of point masses joined by springs, hanging
// from a fixed point under gravity and a random gust per mass and step. It exercises the
// whole simulation contract: parallel force computation (StepContext::parallelFor), a
// reduction whose bits feed back into the state (StepContext::sum), counter-based random
// numbers (StepContext::random) and a state written and read exactly. Each mass is drawn as a
// small octahedron. test_spring_chain_steps() counts the steps taken, for the tests.
#include <engine/plugin.h>
#include <engine/simulation.h>

#include <atomic>
#include <cmath>

namespace {

std::atomic<std::uint64_t> stepsTaken{0};

struct ChainState final : engine::SimulationState {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> velocities;
    double kineticEnergy = 0.0;  // after the last step, from StepContext::sum

    std::unique_ptr<engine::SimulationState> clone() const override { return std::make_unique<ChainState>(*this); }
    void write(engine::StateWriter& writer) const override {
        writer.writeArray(positions);
        writer.writeArray(velocities);
        writer.write(kineticEnergy);
    }
    std::size_t byteSize() const override { return sizeof *this + 2 * positions.size() * sizeof(glm::vec3); }
};

class SpringChain final : public engine::Simulation {
public:
    explicit SpringChain(const engine::Properties& properties)
        : masses_(properties.get<int>("masses", 8, {2, 1000})),
          seed_(std::uint64_t(properties.get<int>("seed", 1, engine::Range::nonNegative()))),
          timeStep_(properties.get<double>("time_step", 1.0 / 240.0, engine::Range::positive())),
          startTime_(properties.get<double>("start_time", 0.0)),
          topologyId_(engine::newTopologyId()) {}

    std::string stateFormat() const override { return "test-spring-chain/1"; }
    double timeStep() const override { return timeStep_; }
    double startTime() const override { return startTime_; }

    std::unique_ptr<engine::SimulationState> initialState() const override {
        auto state = std::make_unique<ChainState>();
        // Horizontal at rest length: the chain swings down from its anchor.
        for (int i = 0; i < masses_; ++i) state->positions.emplace_back(float(i) * kRestLength, 0.0f, 0.0f);
        state->velocities.assign(std::size_t(masses_), glm::vec3(0.0f));
        return state;
    }

    void step(engine::SimulationState& base, const engine::StepContext& context) const override {
        ++stepsTaken;
        auto& state = static_cast<ChainState&>(base);
        const std::size_t count = state.positions.size();
        const float dt = float(context.timeStep);
        // Symplectic Euler: new velocities from the old positions, then new positions.
        const std::vector<glm::vec3> positions = state.positions;
        context.parallelFor(count, 4, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = std::max<std::size_t>(begin, 1); i < end; ++i) {  // mass 0 is the anchor
                glm::vec3 force(0.0f, -9.81f, 0.0f);
                for (std::size_t j : {i - 1, i + 1}) {
                    if (j >= count) continue;
                    const glm::vec3 d = positions[j] - positions[i];
                    const float length = glm::length(d);
                    if (length > 0.0f) force += kStiffness * (length - kRestLength) * (d / length);
                }
                const float gust = context.random(seed_, i) - 0.5f;
                force += glm::vec3(0.0f, 0.0f, gust) - kDamping * state.velocities[i];
                state.velocities[i] += dt * force;
                state.positions[i] += dt * state.velocities[i];
            }
        });
        state.kineticEnergy = context.sum(count, 4, [&](std::size_t begin, std::size_t end) {
            double energy = 0.0;
            for (std::size_t i = begin; i < end; ++i) energy += 0.5 * double(glm::dot(state.velocities[i], state.velocities[i]));
            return energy;
        });
    }

    std::unique_ptr<engine::SimulationState> readState(engine::StateReader& reader) const override {
        auto state = std::make_unique<ChainState>();
        state->positions = reader.readArray<glm::vec3>();
        state->velocities = reader.readArray<glm::vec3>();
        state->kineticEnergy = reader.read<double>();
        if (state->positions.size() != std::size_t(masses_) || state->velocities.size() != state->positions.size())
            throw engine::Error("the state has " + std::to_string(state->positions.size()) + " masses; the chain has " +
                                std::to_string(masses_));
        return state;
    }

    std::shared_ptr<const engine::Shape> shape(const engine::SimulationState& base) const override {
        const auto& state = static_cast<const ChainState&>(base);
        engine::TriangleMesh mesh;
        constexpr float r = 0.08f;
        const glm::vec3 corners[6] = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
        constexpr std::uint32_t faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                               {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
        for (const glm::vec3& centre : state.positions) {
            const auto base = std::uint32_t(mesh.positions.size());
            for (const glm::vec3& corner : corners) mesh.positions.push_back(centre + corner);
            for (const auto& face : faces)
                for (std::uint32_t corner : face) mesh.indices.push_back(base + corner);
        }
        // One topology for every state: backends refit instead of rebuilding.
        return std::make_shared<engine::MeshShape>(std::move(mesh), topologyId_);
    }

private:
    static constexpr float kRestLength = 0.3f;
    static constexpr float kStiffness = 400.0f;
    static constexpr float kDamping = 0.5f;
    int masses_;
    std::uint64_t seed_;
    double timeStep_;
    double startTime_;
    std::uint64_t topologyId_;
};

void registerTypes(engine::Registrar& registrar) {
    registrar.uses<engine::Simulation>();
    registrar.add<engine::Geometry>("test_spring_chain", "a damped spring chain (simulation contract tests)",
                                    [](const engine::Properties& properties, engine::HostServices&) {
                                        return std::make_shared<engine::SimulatedGeometry>(
                                            std::make_shared<SpringChain>(properties));
                                    });
}

}  // namespace

extern "C" __attribute__((visibility("default"))) std::uint64_t test_spring_chain_steps() { return stepsTaken.load(); }

ENGINE_PLUGIN("spring_chain", "Simulation contract test plugin", registerTypes)

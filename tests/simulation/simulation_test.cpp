// The simulated-geometry contract through the spring-chain test plugin: evaluation steps on from
// what it has (never from the start when it need not), any evaluation order gives the same
// bits, the checkpoints stay within their budget, and the thread count changes nothing.

#include <engine/plugin_host.h>
#include <engine/registry.h>
#include <engine/simulation.h>

#include <gtest/gtest.h>

#include <dlfcn.h>

namespace {

constexpr double kFps = 24.0;
constexpr double kTimeStep = 1.0 / 240.0;  // the plugin's default: ten steps a frame

double frameTime(int frame) { return frame / kFps; }

class SimulationTest : public ::testing::Test {
protected:
    void SetUp() override {
        const engine::LoadResult result = host_.load(pluginPath());
        ASSERT_TRUE(result.ok()) << result.message;
        // The plugin counts the steps it takes; the test reads the counter from the library.
        void* library = dlopen(pluginPath().c_str(), RTLD_NOW | RTLD_NOLOAD);
        ASSERT_NE(library, nullptr);
        stepCounter_ = reinterpret_cast<std::uint64_t (*)()>(dlsym(library, "test_spring_chain_steps"));
        dlclose(library);  // the host keeps it loaded
        ASSERT_NE(stepCounter_, nullptr);
    }

    static std::filesystem::path pluginPath() {
        return std::filesystem::path(SPRING_CHAIN_PLUGIN_DIR) / "test_plugin_spring_chain.so";
    }

    std::shared_ptr<engine::SimulatedGeometry> chain(const std::string& json = R"({"type": "test_spring_chain", "masses": 24, "seed": 7})") {
        const engine::Properties properties(engine::parseJson(json, "test.json"), "geometries.chain", {});
        auto geometry = std::dynamic_pointer_cast<engine::SimulatedGeometry>(
            registry_.create(engine::Category::Geometry, properties, services_));
        EXPECT_NE(geometry, nullptr);
        return geometry;
    }

    std::uint64_t stepsTaken() const { return stepCounter_(); }

    static std::vector<std::byte> bytes(const engine::SimulationState& state) {
        engine::StateWriter writer;
        state.write(writer);
        return writer.take();
    }

    engine::Registry registry_;
    engine::PluginHost host_{registry_};
    engine::BasicHostServices services_{registry_};

private:
    std::uint64_t (*stepCounter_)() = nullptr;
};

TEST_F(SimulationTest, FrameTimesLandOnTheirSteps) {
    const auto geometry = chain();
    EXPECT_EQ(geometry->stepsAt(-1.0), 0);
    EXPECT_EQ(geometry->stepsAt(0.0), 0);
    for (int frame = 0; frame <= 1000; ++frame) EXPECT_EQ(geometry->stepsAt(frameTime(frame)), frame * 10) << frame;
    EXPECT_EQ(geometry->stepsAt(frameTime(3) + 0.5 * kTimeStep), 30);  // between steps: the one before
}

TEST_F(SimulationTest, ALaterFrameStepsOnFromTheEarlierOne) {
    const auto geometry = chain();
    const std::uint64_t before = stepsTaken();
    geometry->evaluate(frameTime(100));
    EXPECT_EQ(stepsTaken() - before, 1000u);
    geometry->evaluate(frameTime(200));
    EXPECT_EQ(stepsTaken() - before, 2000u);  // 100 frames more, not 200
    EXPECT_EQ(geometry->stats().steps, 2000);
}

TEST_F(SimulationTest, TheSameStepGivesTheSameShape) {
    const auto geometry = chain();
    const auto shape = geometry->evaluate(frameTime(5));
    const std::uint64_t before = stepsTaken();
    EXPECT_EQ(geometry->evaluate(frameTime(5) + 0.1 * kTimeStep), shape);
    EXPECT_EQ(stepsTaken(), before);
    const auto next = geometry->evaluate(frameTime(6));
    EXPECT_NE(next, shape);
    // The chain's topology never changes: one non-zero id for every step.
    EXPECT_NE(shape->topologyId(), 0u);
    EXPECT_EQ(next->topologyId(), shape->topologyId());
}

TEST_F(SimulationTest, AnyEvaluationOrderGivesTheSameStates) {
    const auto inOrder = chain();
    std::map<int, std::vector<std::byte>> expected;
    for (int frame : {50, 120, 200}) expected[frame] = bytes(*inOrder->stateAt(frameTime(frame)));

    // Out of order, with a budget so small that most checkpoints are thinned out.
    const auto outOfOrder = chain();
    outOfOrder->setCheckpointBudget(8 * 1024);
    for (int frame : {200, 50, 120, 50, 200}) EXPECT_EQ(bytes(*outOfOrder->stateAt(frameTime(frame))), expected[frame]) << frame;
}

TEST_F(SimulationTest, GoingBackStartsFromACheckpointWithinTheBudget) {
    const auto geometry = chain();
    const std::size_t stateBytes = geometry->stateAt(0.0)->byteSize();
    const std::size_t budget = 16 * stateBytes;
    geometry->setCheckpointBudget(budget);
    geometry->evaluate(frameTime(200));  // 2000 steps
    const engine::SimulationStats stats = geometry->stats();
    EXPECT_LE(stats.checkpointBytes, budget);
    EXPECT_GE(stats.checkpointsKept, 8);  // thinned, not emptied
    // Sixteen checkpoints over 2000 steps are at most 256 apart.
    const std::uint64_t before = stepsTaken();
    geometry->evaluate(frameTime(50));
    EXPECT_LE(stepsTaken() - before, 256u);

    // No budget: back to the start, but only this once the current state is behind.
    geometry->setCheckpointBudget(0);
    geometry->evaluate(frameTime(100));
    const std::uint64_t afterForward = stepsTaken();
    geometry->evaluate(frameTime(20));
    EXPECT_EQ(stepsTaken() - afterForward, 200u);
    EXPECT_EQ(geometry->stats().checkpointsKept, 0);
}

TEST_F(SimulationTest, StatesDoNotDependOnTheThreadCount) {
    std::vector<std::vector<std::byte>> results;
    for (int threads : {1, 2, 0}) {
        const auto geometry = chain(R"({"type": "test_spring_chain", "masses": 200, "seed": 3})");
        geometry->setThreads(threads);
        results.push_back(bytes(*geometry->stateAt(frameTime(60))));
    }
    EXPECT_EQ(results[0], results[1]);
    EXPECT_EQ(results[0], results[2]);
}

TEST_F(SimulationTest, StatesRoundTripThroughTheirBytes) {
    const auto geometry = chain();
    const std::unique_ptr<engine::SimulationState> state = geometry->stateAt(frameTime(10));
    const std::vector<std::byte> written = bytes(*state);
    engine::StateReader reader(written.data(), written.size());
    const std::unique_ptr<engine::SimulationState> read = geometry->simulation().readState(reader);
    reader.expectEnd();
    EXPECT_EQ(bytes(*read), written);
}

TEST_F(SimulationTest, TheSeedChangesTheMotion) {
    const auto a = chain(R"({"type": "test_spring_chain", "seed": 1})");
    const auto b = chain(R"({"type": "test_spring_chain", "seed": 2})");
    EXPECT_NE(bytes(*a->stateAt(frameTime(10))), bytes(*b->stateAt(frameTime(10))));
}

TEST(StateReader, RefusesCountsBeyondItsBytesBeforeAllocating) {
    engine::StateWriter writer;
    writer.write<std::uint64_t>(std::uint64_t(1) << 60);  // an array "of 2^60 floats"
    writer.write<float>(1.0f);
    engine::StateReader reader(writer.bytes().data(), writer.bytes().size());
    try {
        reader.readArray<float>();
        FAIL() << "no error";
    } catch (const engine::Error& e) {
        EXPECT_NE(std::string(e.what()).find("only 4 bytes are left"), std::string::npos) << e.what();
    }
}

TEST(StateReader, RefusesReadsPastTheEndAndBytesLeftOver) {
    engine::StateWriter writer;
    writer.write<std::uint32_t>(7);
    engine::StateReader reader(writer.bytes().data(), writer.bytes().size());
    EXPECT_THROW(reader.read<std::uint64_t>(), engine::Error);
    engine::StateReader again(writer.bytes().data(), writer.bytes().size());
    EXPECT_THROW(again.expectEnd(), engine::Error);
    EXPECT_EQ(again.read<std::uint32_t>(), 7u);
    EXPECT_NO_THROW(again.expectEnd());
}

TEST(StepContext, SumsInChunkOrderForAnyThreadCount) {
    // Terms of very different sizes: an order that depended on the threads would show.
    std::vector<double> terms;
    for (int i = 0; i < 10000; ++i) terms.push_back((i % 7 == 0 ? 1e12 : 1.0) * (i % 2 ? -1.0 : 1.0) + 1e-3 * i);
    std::vector<double> sums;
    for (int threads : {1, 2, 0}) {
        engine::StepContext context;
        context.threads = threads;
        sums.push_back(context.sum(terms.size(), 16, [&](std::size_t begin, std::size_t end) {
            double part = 0.0;
            for (std::size_t i = begin; i < end; ++i) part += terms[i];
            return part;
        }));
    }
    EXPECT_EQ(sums[0], sums[1]);
    EXPECT_EQ(sums[0], sums[2]);
}

TEST(StepContext, RandomNumbersDependOnSeedStepAndItemOnly) {
    engine::StepContext a, b;
    a.stepIndex = b.stepIndex = 41;
    EXPECT_EQ(a.random(5, 9), b.random(5, 9));
    b.stepIndex = 42;
    EXPECT_NE(a.random(5, 9), b.random(5, 9));
    EXPECT_NE(a.random(5, 9), a.random(6, 9));
    EXPECT_NE(a.random(5, 9), a.random(5, 10));
    for (std::uint64_t item = 0; item < 1000; ++item) {
        const float u = a.random(1, item);
        EXPECT_GE(u, 0.0f);
        EXPECT_LT(u, 1.0f);
    }
}

}  // namespace

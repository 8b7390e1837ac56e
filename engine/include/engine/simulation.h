#pragma once

// Simulated geometry: shapes that can only be found by stepping a state forward from a start
// time (cloth, particles, flocks). A plugin writes a Simulation, the physics; the engine's
// SimulatedGeometry owns the stepping, the in-memory checkpoints and the baked cache, so that
// every simulation gets them the same way. The contract (docs/simulation.md):
//
// - Fixed step. The state at time t is the state after stepsAt(t) = floor((t - start) / dt)
//   steps (0 before the start; a time within a millionth of a step below a step boundary
//   counts as on it, so that frame times computed as frame / fps land on their step). There
//   is no interpolation between steps: a simulation that wants smooth sub-frame motion picks
//   a smaller step.
// - Deterministic. step() gives bit-identical results for the same state and step index on
//   any thread count and any machine with the same build: no unseeded randomness (use
//   StepContext::random, a counter-based generator, or a seed kept in the state), no
//   dependence on the order threads finish (reduce through StepContext::sum, which adds in a
//   fixed order), no reading of anything but the state, the step index and the simulation's
//   own immutable parameters.
// - A state the engine can copy (clone) and store (write, Simulation::readState), tagged
//   with a format the plugin chooses ("cloth/2"): a cache written by a build whose state
//   format differs is refused, never misread.

#include <engine/api.h>
#include <engine/error.h>
#include <engine/geometry.h>

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace engine {

class Scene;

// State files store numbers as their little-endian bytes.
static_assert(std::endian::native == std::endian::little, "simulation state files assume a little-endian host");

// Builds the bytes of a state (SimulationState::write). Values are stored as their bytes, so
// a state read back is bit-identical to the one written.
class ENGINE_API StateWriter {
public:
    template <class T>
    void write(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>, "write plain values; write containers item by item or with writeArray");
        append(&value, sizeof value);
    }
    // The count, then the items: StateReader::readArray reads it back.
    template <class T>
    void writeArray(const std::vector<T>& items) {
        static_assert(std::is_trivially_copyable_v<T>);
        write<std::uint64_t>(items.size());
        append(items.data(), items.size() * sizeof(T));
    }
    void writeString(const std::string& text);

    const std::vector<std::byte>& bytes() const { return bytes_; }
    std::vector<std::byte> take() { return std::move(bytes_); }

private:
    void append(const void* data, std::size_t size);
    std::vector<std::byte> bytes_;
};

// Reads what a StateWriter wrote. Every read checks that the bytes are there first (an array's
// count against the bytes left, before allocating), so a truncated or corrupt state throws
// engine::Error instead of reading past the end or allocating a huge buffer.
class ENGINE_API StateReader {
public:
    StateReader(const std::byte* data, std::size_t size) : data_(data), size_(size) {}

    template <class T>
    T read() {
        static_assert(std::is_trivially_copyable_v<T>);
        T value;
        std::memcpy(&value, take(sizeof value), sizeof value);
        return value;
    }
    template <class T>
    std::vector<T> readArray() {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto count = read<std::uint64_t>();
        if (count > remaining() / sizeof(T))
            throw Error("state holds an array of " + std::to_string(count) + " items but only " +
                        std::to_string(remaining()) + " bytes are left");
        std::vector<T> items(static_cast<std::size_t>(count));
        std::memcpy(items.data(), take(items.size() * sizeof(T)), items.size() * sizeof(T));
        return items;
    }
    std::string readString();

    std::size_t remaining() const { return size_ - offset_; }
    // Throws unless every byte was read: a state of the right format is read exactly.
    void expectEnd() const;

private:
    const std::byte* take(std::size_t size);
    const std::byte* data_;
    std::size_t size_;
    std::size_t offset_ = 0;
};

// The plugin's state of one simulation at one step: positions, velocities, random seeds...
class ENGINE_API SimulationState {
public:
    virtual ~SimulationState();
    virtual std::unique_ptr<SimulationState> clone() const = 0;
    // Everything step() and shape() read, so that Simulation::readState restores it exactly.
    virtual void write(StateWriter& writer) const = 0;
    // Memory held, in bytes (approximately): the checkpoint budget counts it.
    virtual std::size_t byteSize() const = 0;
};

// What step() may use besides the state: its place in time and deterministic parallel help.
class ENGINE_API StepContext {
public:
    std::int64_t stepIndex = 0;  // steps already taken: this step goes from stepIndex to stepIndex + 1
    double time = 0.0;           // the time at the start of the step, start + stepIndex * timeStep
    double timeStep = 0.0;

    // Calls body(begin, end) for the chunks [0, grain), [grain, 2 grain), ... of [0, count),
    // concurrently on the simulation's threads. The chunks depend on count and grain only,
    // never on the thread count; chunks must write disjoint data.
    void parallelFor(std::size_t count, std::size_t grain, const std::function<void(std::size_t, std::size_t)>& body) const;
    // The sum of part(begin, end) over the same chunks, added in chunk order: the same bits
    // for any thread count.
    double sum(std::size_t count, std::size_t grain, const std::function<double(std::size_t, std::size_t)>& part) const;
    // A uniform number in [0, 1) that depends only on (seed, stepIndex, item): the same
    // whichever thread draws it, and in whichever order.
    float random(std::uint64_t seed, std::uint64_t item) const;

    int threads = 0;  // for parallelFor and sum; 0: every core (SimulatedGeometry::setThreads)
};

// The physics of one simulated geometry, written by a plugin. Immutable after construction:
// everything that changes lives in the SimulationState.
class ENGINE_API Simulation {
public:
    // Its entry in ENGINE_PLUGIN_INTERFACE_VERSIONS: a plugin declares registrar.uses<Simulation>().
    static constexpr const char* kInterface = "simulation";

    virtual ~Simulation();

    // The state format, e.g. "cloth/2": change it whenever write() changes.
    virtual std::string stateFormat() const = 0;
    virtual double timeStep() const = 0;        // seconds, > 0
    virtual double startTime() const { return 0.0; }  // seconds: the time of the initial state

    virtual std::unique_ptr<SimulationState> initialState() const = 0;
    // Advances `state` by one step (context.timeStep seconds). Deterministic: see above.
    virtual void step(SimulationState& state, const StepContext& context) const = 0;
    // Reads what SimulationState::write wrote (check everything: the bytes may come from a
    // damaged file; StateReader checks sizes). Throws engine::Error on malformed bytes.
    virtual std::unique_ptr<SimulationState> readState(StateReader& reader) const = 0;
    // The shape to render for a state. A simulation whose topology stays fixed should return
    // the same Shape::topologyId() for every state, so backends update buffers in place.
    virtual std::shared_ptr<const Shape> shape(const SimulationState& state) const = 0;
};

// Where a SimulatedGeometry's states come from, for statistics and tests.
struct SimulationStats {
    std::int64_t steps = 0;             // Simulation::step calls
    std::int64_t checkpointsKept = 0;   // in memory now
    std::size_t checkpointBytes = 0;    // their SimulationState::byteSize, summed
    std::int64_t statesRead = 0;        // from a baked cache
};

class SimulationCache;

// The geometry a simulation plugin returns from its factory:
//     return std::make_shared<engine::SimulatedGeometry>(std::make_shared<ClothSimulation>(...));
// evaluate(t) starts from the latest state at or before stepsAt(t) that it has (the current
// state, an in-memory checkpoint, or a baked cache file) and steps forward; it re-simulates
// from the start only when it has nothing earlier.
//
// Checkpoints: a copy of the state every `interval` steps, the interval starting at 1 and
// doubling (every other checkpoint dropped) whenever their bytes pass the budget, so they stay
// within it and spread evenly over the time simulated so far. Going back to an earlier time
// costs at most `interval` steps.
class ENGINE_API SimulatedGeometry final : public Geometry {
public:
    static constexpr std::size_t kDefaultCheckpointBudget = std::size_t(256) << 20;  // bytes
    // The latest time a simulation may be asked for, in steps (a guard against a typo of a
    // frame number simulating for days).
    static constexpr std::int64_t kMaxSteps = std::int64_t(1) << 40;

    // Throws engine::Error if the simulation's time step is not a positive finite number or
    // its start time is not finite.
    explicit SimulatedGeometry(std::shared_ptr<const Simulation> simulation);
    ~SimulatedGeometry() override;

    bool isAnimated() const override { return true; }
    // The shape of stateAt(time). The same step gives the same Shape pointer back.
    std::shared_ptr<const Shape> evaluate(double time) const override;

    std::int64_t stepsAt(double time) const;
    // A copy of the state after stepsAt(time) steps.
    std::unique_ptr<SimulationState> stateAt(double time) const;

    const Simulation& simulation() const { return *simulation_; }
    SimulationStats stats() const;

    // Settings the application makes before evaluating (configureSimulations does them all).
    void setThreads(int threads);                 // for StepContext::parallelFor; 0: every core
    void setCheckpointBudget(std::size_t bytes);  // 0: no checkpoints, only the current state
    // States baked for this geometry (named `name` in the cache) are read instead of simulated.
    void setCache(std::shared_ptr<const SimulationCache> cache, std::string name);

private:
    struct Timeline;
    std::shared_ptr<const Simulation> simulation_;
    std::unique_ptr<Timeline> timeline_;  // mutable state behind a mutex: evaluate() is const
};

// ---- baking -------------------------------------------------------------------------------
//
// A cache folder holds manifest.json (the scene file's hash, the frames, and per geometry its
// state format, time step and start time) and one file per simulated geometry and frame,
// <geometry>.<frame, 4 digits at least>.state. See docs/simulation.md for both formats.

struct BakeFrames {
    int first = 0;
    int last = 0;
    int step = 1;
    bool contains(int frame) const { return frame >= first && frame <= last && (frame - first) % step == 0; }
};

// An opened cache folder: its manifest read and checked against a scene.
class ENGINE_API SimulationCache {
public:
    // Reads folder/manifest.json and checks it against the scene: the scene file's hash, the
    // frame rate, and every simulated geometry's state format, time step and start time.
    // Throws engine::Error naming the file and what differs.
    static std::shared_ptr<const SimulationCache> open(const std::filesystem::path& folder, const Scene& scene);

    const std::filesystem::path& folder() const { return folder_; }
    const BakeFrames& frames() const { return frames_; }
    double framesPerSecond() const { return framesPerSecond_; }
    // folder/<geometry>.<frame>.state, the frame with four digits at least.
    static std::filesystem::path statePath(const std::filesystem::path& folder, const std::string& geometry, int frame);

    // Reads one state file, checking its header, size, checksum, format and step index, and
    // that the simulation reads its bytes exactly. Errors name the file.
    std::unique_ptr<SimulationState> readState(const std::string& geometry, int frame, const Simulation& simulation,
                                               std::int64_t expectedStep) const;

private:
    SimulationCache() = default;
    std::filesystem::path folder_;
    BakeFrames frames_;
    double framesPerSecond_ = 0.0;
};

struct SimulationSettings {
    int threads = 0;                                                   // 0: every core
    std::size_t checkpointBudget = SimulatedGeometry::kDefaultCheckpointBudget;  // per geometry
    std::filesystem::path cacheFolder;                                 // empty: simulate
};

// The scene's simulated geometries, with their names (Scene::geometryNames).
ENGINE_API std::vector<std::pair<std::string, SimulatedGeometry*>> simulatedGeometries(const Scene& scene);

// Applies settings to every simulated geometry of the scene; with a cache folder, opens it
// (SimulationCache::open, which throws on any mismatch) so that evaluation reads it.
ENGINE_API void configureSimulations(const Scene& scene, const SimulationSettings& settings);

struct BakeReport {
    int framesWritten = 0;
    std::size_t geometries = 0;
    bool cancelled = false;
};

// Simulates every simulated geometry of the scene through `frames` once, in order, and writes
// each frame's state into `folder` (created if missing), each file atomically; the manifest is
// written last, so a folder without one is a bake that did not finish. An existing manifest is
// removed first. Throws engine::Error if the scene has no simulated geometry or a geometry's
// name cannot be a file name. `progress(done, total)` is called after each frame; `cancel` is
// polled between frames (a cancelled bake writes no manifest).
ENGINE_API BakeReport bakeSimulations(const Scene& scene, const BakeFrames& frames, const std::filesystem::path& folder,
                                      const std::function<void(int done, int total)>& progress = {},
                                      const std::atomic<bool>* cancel = nullptr);

}  // namespace engine

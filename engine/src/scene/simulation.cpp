// Simulated geometry: stepping with checkpoints, deterministic parallel helpers for steps, and
// the baked cache (manifest and state files).

#include <engine/atomic_file.h>
#include <engine/hash.h>
#include <engine/integrator.h>
#include <engine/scene.h>
#include <engine/simulation.h>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

namespace engine {

namespace fs = std::filesystem;

// ---- state bytes --------------------------------------------------------------------------

namespace {

// resize and memcpy rather than insert: GCC 12 warns falsely about inserting a few bytes.
void appendBytes(std::vector<std::byte>& bytes, const void* data, std::size_t size) {
    if (size == 0) return;
    const std::size_t at = bytes.size();
    bytes.resize(at + size);
    std::memcpy(bytes.data() + at, data, size);
}

}  // namespace

void StateWriter::append(const void* data, std::size_t size) { appendBytes(bytes_, data, size); }

void StateWriter::writeString(const std::string& text) {
    write<std::uint64_t>(text.size());
    append(text.data(), text.size());
}

const std::byte* StateReader::take(std::size_t size) {
    if (size > remaining())
        throw Error("state ends early: " + std::to_string(size) + " bytes wanted, " + std::to_string(remaining()) + " left");
    const std::byte* at = data_ + offset_;
    offset_ += size;
    return at;
}

std::string StateReader::readString() {
    const auto size = read<std::uint64_t>();
    if (size > remaining())
        throw Error("state holds a string of " + std::to_string(size) + " bytes but only " + std::to_string(remaining()) +
                    " bytes are left");
    const std::byte* at = take(static_cast<std::size_t>(size));
    return std::string(reinterpret_cast<const char*>(at), static_cast<std::size_t>(size));
}

void StateReader::expectEnd() const {
    if (remaining() != 0) throw Error("state has " + std::to_string(remaining()) + " bytes more than its format reads");
}

SimulationState::~SimulationState() = default;
Simulation::~Simulation() = default;

// ---- steps --------------------------------------------------------------------------------

namespace {

std::size_t chunkCount(std::size_t count, std::size_t grain) { return grain == 0 ? 0 : (count + grain - 1) / grain; }

// Runs work() on `threads` threads (0: TBB's default arena, every core).
template <class F>
void onThreads(int threads, F&& work) {
    if (threads > 0) {
        tbb::task_arena arena(threads);
        arena.execute(work);
    } else {
        work();
    }
}

}  // namespace

void StepContext::parallelFor(std::size_t count, std::size_t grain,
                              const std::function<void(std::size_t, std::size_t)>& body) const {
    if (grain == 0) throw Error("StepContext::parallelFor: grain must be at least 1");
    const std::size_t chunks = chunkCount(count, grain);
    onThreads(threads, [&] {
        tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t chunk) {
            body(chunk * grain, std::min(count, (chunk + 1) * grain));
        });
    });
}

double StepContext::sum(std::size_t count, std::size_t grain, const std::function<double(std::size_t, std::size_t)>& part) const {
    if (grain == 0) throw Error("StepContext::sum: grain must be at least 1");
    // Each chunk's partial sum in its own slot, then the slots added in order: the result
    // does not depend on which thread ran which chunk, or when.
    std::vector<double> partials(chunkCount(count, grain), 0.0);
    parallelFor(count, grain, [&](std::size_t begin, std::size_t end) { partials[begin / grain] = part(begin, end); });
    double total = 0.0;
    for (double partial : partials) total += partial;
    return total;
}

float StepContext::random(std::uint64_t seed, std::uint64_t item) const {
    // The renderer's PCG32: a stream per (seed, step) gives the seed of a stream per item.
    Rng stepStream(seed, std::uint64_t(stepIndex));
    const std::uint64_t high = stepStream.nextUInt();
    const std::uint64_t stepSeed = (high << 32) | stepStream.nextUInt();
    Rng itemStream(stepSeed, item);
    return itemStream.next1D();
}

// ---- the timeline of one simulated geometry -----------------------------------------------

namespace {

std::int64_t stepsFor(double time, double startTime, double timeStep) {
    if (!std::isfinite(time)) throw Error("a simulation cannot be evaluated at a time that is not finite");
    const double steps = (time - startTime) / timeStep;
    if (steps <= 0.0) return 0;
    // Frame times (frame / fps) may land a rounding error below the step they mean.
    const double whole = std::floor(steps + 1e-6);
    if (whole > double(SimulatedGeometry::kMaxSteps))
        throw Error("time " + std::to_string(time) + " s is more than " + std::to_string(SimulatedGeometry::kMaxSteps) +
                    " simulation steps after the start");
    return std::int64_t(whole);
}

}  // namespace

struct SimulatedGeometry::Timeline {
    std::mutex mutex;
    int threads = 0;
    std::size_t budget = kDefaultCheckpointBudget;
    std::shared_ptr<const SimulationCache> cache;
    std::string cacheName;

    // The state evaluation reached last; stepping goes on from it when time moves forward.
    std::unique_ptr<SimulationState> current;
    std::int64_t currentStep = -1;  // -1: no current state
    // Copies every `interval` steps, by step index, with the bytes each counts for.
    struct Checkpoint {
        std::unique_ptr<SimulationState> state;
        std::size_t bytes = 0;
    };
    std::map<std::int64_t, Checkpoint> checkpoints;
    std::int64_t interval = 1;
    std::size_t checkpointBytes = 0;
    // The shape of the last evaluate(), so that one step gives one Shape pointer.
    std::shared_ptr<const Shape> shape;
    std::int64_t shapeStep = -1;
    std::int64_t steps = 0;
    std::int64_t statesRead = 0;

    void dropCheckpoints() {
        checkpoints.clear();
        checkpointBytes = 0;
        interval = 1;
    }

    void keepCheckpoint(std::int64_t step) {
        // Each counts for a byte at least, so that the budget also bounds their number.
        const std::size_t bytes = std::max<std::size_t>(current->byteSize(), 1);
        if (bytes > budget || checkpoints.count(step)) return;
        checkpoints.emplace(step, Checkpoint{current->clone(), bytes});
        checkpointBytes += bytes;
        // Over budget: keep every other one, so that those left stay evenly spread.
        while (checkpointBytes > budget) {
            interval *= 2;
            for (auto it = checkpoints.begin(); it != checkpoints.end();) {
                if (it->first % interval == 0) {
                    ++it;
                    continue;
                }
                checkpointBytes -= it->second.bytes;
                it = checkpoints.erase(it);
            }
        }
    }

    // The latest baked frame whose state is at or before `step`, as (frame, its step); none: -1.
    std::pair<int, std::int64_t> bakedAtOrBefore(std::int64_t step, const Simulation& simulation) const {
        if (!cache) return {0, -1};
        const BakeFrames& frames = cache->frames();
        const auto stepOf = [&](std::int64_t index) {
            const int frame = int(frames.first + index * frames.step);
            return std::pair{frame, stepsFor(frame / cache->framesPerSecond(), simulation.startTime(), simulation.timeStep())};
        };
        // Binary search: a frame's step grows with the frame.
        std::int64_t low = 0, high = (std::int64_t(frames.last) - frames.first) / frames.step;  // inclusive
        if (stepOf(low).second > step) return {0, -1};
        while (low < high) {
            const std::int64_t middle = low + (high - low + 1) / 2;
            if (stepOf(middle).second <= step) low = middle;
            else high = middle - 1;
        }
        return stepOf(low);
    }

    // Makes `current` the state after `target` steps, from the latest state at or before it.
    void advanceTo(std::int64_t target, const Simulation& simulation) {
        if (current && currentStep == target) return;
        std::int64_t from = current && currentStep <= target ? currentStep : -1;
        auto checkpoint = checkpoints.upper_bound(target);
        const bool useCheckpoint = checkpoint != checkpoints.begin() && std::prev(checkpoint)->first > from;
        if (useCheckpoint) from = std::prev(checkpoint)->first;
        const auto [bakedFrame, bakedStep] = bakedAtOrBefore(target, simulation);
        try {
            if (bakedStep > from) {
                current = cache->readState(cacheName, bakedFrame, simulation, bakedStep);
                currentStep = bakedStep;
                ++statesRead;
            } else if (useCheckpoint) {
                current = std::prev(checkpoint)->second.state->clone();
                currentStep = from;
            } else if (from < 0) {
                current = simulation.initialState();
                if (!current) throw Error("the simulation gave no initial state");
                currentStep = 0;
            }
            StepContext context;
            context.timeStep = simulation.timeStep();
            context.threads = threads;
            while (currentStep < target) {
                context.stepIndex = currentStep;
                context.time = simulation.startTime() + double(currentStep) * context.timeStep;
                simulation.step(*current, context);
                ++currentStep;
                ++steps;
                if (currentStep % interval == 0) keepCheckpoint(currentStep);
            }
        } catch (...) {
            // A step that threw may have left the state half-updated.
            current.reset();
            currentStep = -1;
            throw;
        }
    }
};

SimulatedGeometry::SimulatedGeometry(std::shared_ptr<const Simulation> simulation)
    : simulation_(std::move(simulation)), timeline_(std::make_unique<Timeline>()) {
    if (!simulation_) throw Error("a simulated geometry needs a simulation");
    const double step = simulation_->timeStep();
    if (!(std::isfinite(step) && step > 0.0))
        throw Error("the simulation's time step (" + std::to_string(step) + " s) must be a positive number");
    if (!std::isfinite(simulation_->startTime())) throw Error("the simulation's start time is not finite");
}

SimulatedGeometry::~SimulatedGeometry() = default;

std::int64_t SimulatedGeometry::stepsAt(double time) const {
    return stepsFor(time, simulation_->startTime(), simulation_->timeStep());
}

std::shared_ptr<const Shape> SimulatedGeometry::evaluate(double time) const {
    const std::int64_t target = stepsAt(time);
    std::lock_guard lock(timeline_->mutex);
    Timeline& timeline = *timeline_;
    if (timeline.shape && timeline.shapeStep == target) return timeline.shape;
    timeline.advanceTo(target, *simulation_);
    std::shared_ptr<const Shape> shape = simulation_->shape(*timeline.current);
    if (!shape) throw Error("the simulation gave no shape for step " + std::to_string(target));
    timeline.shape = std::move(shape);
    timeline.shapeStep = target;
    return timeline.shape;
}

std::unique_ptr<SimulationState> SimulatedGeometry::stateAt(double time) const {
    const std::int64_t target = stepsAt(time);
    std::lock_guard lock(timeline_->mutex);
    timeline_->advanceTo(target, *simulation_);
    return timeline_->current->clone();
}

SimulationStats SimulatedGeometry::stats() const {
    std::lock_guard lock(timeline_->mutex);
    return {timeline_->steps, std::int64_t(timeline_->checkpoints.size()), timeline_->checkpointBytes, timeline_->statesRead};
}

void SimulatedGeometry::setThreads(int threads) {
    std::lock_guard lock(timeline_->mutex);
    timeline_->threads = std::max(threads, 0);
}

void SimulatedGeometry::setCheckpointBudget(std::size_t bytes) {
    std::lock_guard lock(timeline_->mutex);
    timeline_->budget = bytes;
    timeline_->dropCheckpoints();
}

void SimulatedGeometry::setCache(std::shared_ptr<const SimulationCache> cache, std::string name) {
    std::lock_guard lock(timeline_->mutex);
    timeline_->cache = std::move(cache);
    timeline_->cacheName = std::move(name);
}

// ---- the cache folder ---------------------------------------------------------------------

namespace {

constexpr char kManifestName[] = "manifest.json";
constexpr char kManifestFormat[] = "engine-simulation-cache";
constexpr int kManifestVersion = 1;
constexpr char kStateMagic[8] = {'E', 'N', 'G', 'S', 'T', 'A', 'T', 'E'};
constexpr std::uint32_t kStateFileVersion = 1;
constexpr std::uint32_t kMaxFormatLength = 256;

std::string hex(std::uint64_t value) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
    return text;
}

std::string sceneHash(const Scene& scene) {
    if (scene.file.empty()) throw Error("a scene that was not loaded from a file cannot be baked");
    std::ifstream in(scene.file, std::ios::binary);
    if (!in) throw Error("cannot read " + scene.file.string() + " to hash it");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string bytes = text.str();
    return "fnv1a64:" + hex(fnv1a64(bytes.data(), bytes.size()));
}

// A geometry name is part of its files' names: plain characters only, so that a cache
// folder works on every file system.
void checkCacheName(const std::string& name) {
    const bool plain = !name.empty() && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    });
    if (!plain)
        throw Error("simulated geometry \"" + name + "\" cannot name cache files: name it in \"geometries\" with letters, "
                    "digits, '_', '-' and '.' (not first)");
}

template <class T>
void put(std::vector<std::byte>& bytes, const T& value) {
    appendBytes(bytes, &value, sizeof value);
}

void writeBytes(const fs::path& path, const std::vector<std::byte>& bytes) {
    writeAtomically(path, [&](const fs::path& temporary) {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        out.close();
        if (!out) throw Error("cannot write " + path.string());
    });
}

// header: magic, file version, format length and text, step index, payload size; then the
// payload and its FNV-1a hash.
std::vector<std::byte> stateFileBytes(const std::string& format, std::int64_t step, const std::vector<std::byte>& payload) {
    std::vector<std::byte> bytes;
    bytes.reserve(payload.size() + format.size() + 40);
    appendBytes(bytes, kStateMagic, sizeof kStateMagic);
    put(bytes, kStateFileVersion);
    put(bytes, std::uint32_t(format.size()));
    appendBytes(bytes, format.data(), format.size());
    put(bytes, step);
    put(bytes, std::uint64_t(payload.size()));
    appendBytes(bytes, payload.data(), payload.size());
    put(bytes, fnv1a64(payload.data(), payload.size()));
    return bytes;
}

const nlohmann::json& member(const nlohmann::json& object, const char* key, const fs::path& file) {
    if (!object.is_object() || !object.contains(key)) throw Error(file.string() + ": the manifest has no \"" + key + "\"");
    return object.at(key);
}

}  // namespace

fs::path SimulationCache::statePath(const fs::path& folder, const std::string& geometry, int frame) {
    char digits[16];
    std::snprintf(digits, sizeof digits, "%04d", frame);
    return folder / (geometry + "." + digits + ".state");
}

std::shared_ptr<const SimulationCache> SimulationCache::open(const fs::path& folder, const Scene& scene) {
    const fs::path manifestPath = folder / kManifestName;
    std::ifstream in(manifestPath);
    if (!in) {
        if (!fs::is_directory(folder)) throw Error("simulation cache " + folder.string() + " does not exist (bake it with --bake)");
        throw Error(manifestPath.string() + " is missing: the bake into " + folder.string() + " did not finish");
    }
    nlohmann::json manifest;
    try {
        manifest = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw Error(manifestPath.string() + ": not a valid manifest (" + e.what() + ")");
    }
    std::shared_ptr<SimulationCache> cache(new SimulationCache);
    cache->folder_ = folder;
    try {
        if (member(manifest, "format", manifestPath) != kManifestFormat)
            throw Error(manifestPath.string() + ": not a simulation cache manifest");
        if (member(manifest, "version", manifestPath) != kManifestVersion)
            throw Error(manifestPath.string() + ": manifest version " + member(manifest, "version", manifestPath).dump() +
                        " is not the version this build reads (" + std::to_string(kManifestVersion) + ")");
        const std::string hash = member(manifest, "scene_hash", manifestPath).get<std::string>();
        if (hash != sceneHash(scene))
            throw Error(manifestPath.string() + ": the cache was baked from another version of the scene file (" +
                        member(manifest, "scene", manifestPath).get<std::string>() + ", " + hash + "; " +
                        scene.file.string() + " is " + sceneHash(scene) + "): bake it again");
        cache->framesPerSecond_ = member(manifest, "fps", manifestPath).get<double>();
        if (cache->framesPerSecond_ != scene.settings.framesPerSecond)
            throw Error(manifestPath.string() + ": the cache was baked at " + member(manifest, "fps", manifestPath).dump() +
                        " frames per second, the scene has " + std::to_string(scene.settings.framesPerSecond));
        const nlohmann::json& frames = member(manifest, "frames", manifestPath);
        cache->frames_ = {member(frames, "first", manifestPath).get<int>(), member(frames, "last", manifestPath).get<int>(),
                          member(frames, "step", manifestPath).get<int>()};
        if (cache->frames_.step < 1 || cache->frames_.last < cache->frames_.first)
            throw Error(manifestPath.string() + ": \"frames\" is not a range of frames");
        const nlohmann::json& geometries = member(manifest, "geometries", manifestPath);
        for (const auto& [name, geometry] : simulatedGeometries(scene)) {
            if (!geometries.is_object() || !geometries.contains(name))
                throw Error(manifestPath.string() + ": simulated geometry \"" + name + "\" is not in the cache: bake it again");
            const nlohmann::json& entry = geometries.at(name);
            const Simulation& simulation = geometry->simulation();
            const std::string format = member(entry, "state_format", manifestPath).get<std::string>();
            if (format != simulation.stateFormat())
                throw Error(manifestPath.string() + ": geometry \"" + name + "\" was baked with state format \"" + format +
                            "\"; this build's is \"" + simulation.stateFormat() + "\": bake it again");
            if (member(entry, "time_step", manifestPath).get<double>() != simulation.timeStep() ||
                member(entry, "start_time", manifestPath).get<double>() != simulation.startTime())
                throw Error(manifestPath.string() + ": geometry \"" + name +
                            "\" was baked with another time step or start time: bake it again");
        }
    } catch (const nlohmann::json::exception& e) {
        throw Error(manifestPath.string() + ": malformed manifest (" + e.what() + ")");
    }
    return cache;
}

std::unique_ptr<SimulationState> SimulationCache::readState(const std::string& geometry, int frame,
                                                            const Simulation& simulation, std::int64_t expectedStep) const {
    const fs::path path = statePath(folder_, geometry, frame);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("simulation cache file " + path.string() + " is missing (frame " + std::to_string(frame) + " of \"" + geometry + "\")");
    std::error_code ec;
    const std::uintmax_t fileSize = fs::file_size(path, ec);
    if (ec) throw Error("cannot read the size of " + path.string());
    const auto fail = [&](const std::string& why) { return Error("simulation cache file " + path.string() + " " + why); };
    auto readRaw = [&](void* into, std::size_t size) {
        in.read(static_cast<char*>(into), std::streamsize(size));
        if (!in) throw fail("is truncated (" + std::to_string(fileSize) + " bytes)");
    };

    char magic[sizeof kStateMagic];
    readRaw(magic, sizeof magic);
    if (!std::equal(magic, magic + sizeof magic, kStateMagic)) throw fail("is not a simulation state file");
    std::uint32_t version = 0, formatLength = 0;
    readRaw(&version, sizeof version);
    if (version != kStateFileVersion)
        throw fail("has file version " + std::to_string(version) + "; this build reads " + std::to_string(kStateFileVersion));
    readRaw(&formatLength, sizeof formatLength);
    if (formatLength > kMaxFormatLength) throw fail("is corrupt (a state format of " + std::to_string(formatLength) + " bytes)");
    std::string format(formatLength, '\0');
    readRaw(format.data(), formatLength);
    if (format != simulation.stateFormat())
        throw fail("holds state format \"" + format + "\"; this build's is \"" + simulation.stateFormat() + "\"");
    std::int64_t step = 0;
    std::uint64_t payloadSize = 0;
    readRaw(&step, sizeof step);
    readRaw(&payloadSize, sizeof payloadSize);
    if (step != expectedStep)
        throw fail("holds step " + std::to_string(step) + "; frame " + std::to_string(frame) + " is step " + std::to_string(expectedStep));
    // The sizes must add up before the payload is allocated.
    const std::uintmax_t header = sizeof kStateMagic + 2 * sizeof(std::uint32_t) + formatLength + sizeof step + sizeof payloadSize;
    const std::uintmax_t expectedSize = header + payloadSize + sizeof(std::uint64_t);
    if (payloadSize > fileSize || expectedSize != fileSize)
        throw fail(std::string("is ") + (fileSize < expectedSize ? "truncated" : "corrupt") + " (" + std::to_string(fileSize) +
                   " bytes; its header says " + std::to_string(expectedSize) + ")");
    std::vector<std::byte> payload(static_cast<std::size_t>(payloadSize));
    readRaw(payload.data(), payload.size());
    std::uint64_t checksum = 0;
    readRaw(&checksum, sizeof checksum);
    if (checksum != fnv1a64(payload.data(), payload.size())) throw fail("is corrupt (its checksum does not match)");
    try {
        StateReader reader(payload.data(), payload.size());
        std::unique_ptr<SimulationState> state = simulation.readState(reader);
        reader.expectEnd();
        if (!state) throw Error("the simulation read no state");
        return state;
    } catch (const Error& e) {
        throw fail(std::string("cannot be read: ") + e.what());
    }
}

std::vector<std::pair<std::string, SimulatedGeometry*>> simulatedGeometries(const Scene& scene) {
    std::vector<std::pair<std::string, SimulatedGeometry*>> result;
    for (std::size_t i = 0; i < scene.geometries.size(); ++i) {
        auto* geometry = dynamic_cast<SimulatedGeometry*>(scene.geometries[i].get());
        if (!geometry) continue;
        result.emplace_back(i < scene.geometryNames.size() ? scene.geometryNames[i] : std::to_string(i), geometry);
    }
    return result;
}

void configureSimulations(const Scene& scene, const SimulationSettings& settings) {
    const auto geometries = simulatedGeometries(scene);
    std::shared_ptr<const SimulationCache> cache;
    if (!settings.cacheFolder.empty()) cache = SimulationCache::open(settings.cacheFolder, scene);
    for (const auto& [name, geometry] : geometries) {
        geometry->setThreads(settings.threads);
        geometry->setCheckpointBudget(settings.checkpointBudget);
        geometry->setCache(cache, name);
    }
}

BakeReport bakeSimulations(const Scene& scene, const BakeFrames& frames, const fs::path& folder,
                           const std::function<void(int, int)>& progress, const std::atomic<bool>* cancel) {
    const auto geometries = simulatedGeometries(scene);
    if (geometries.empty()) throw Error("the scene has no simulated geometry: there is nothing to bake");
    if (frames.step < 1 || frames.last < frames.first) throw Error("the frames to bake are not a range");
    for (const auto& [name, geometry] : geometries) checkCacheName(name);
    const std::string hash = sceneHash(scene);

    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder)) throw Error("cannot create the cache folder " + folder.string());
    // Until the new manifest is written the folder is an unfinished bake, never a stale one.
    fs::remove(folder / kManifestName, ec);
    if (ec) throw Error("cannot remove the old " + (folder / kManifestName).string());

    BakeReport report;
    report.geometries = geometries.size();
    const int total = int((std::int64_t(frames.last) - frames.first) / frames.step + 1);
    for (std::int64_t frame = frames.first; frame <= frames.last; frame += frames.step) {
        if (cancel && cancel->load()) {
            report.cancelled = true;
            return report;
        }
        const double time = scene.frameTime(int(frame));
        for (const auto& [name, geometry] : geometries) {
            const std::unique_ptr<SimulationState> state = geometry->stateAt(time);
            StateWriter writer;
            state->write(writer);
            writeBytes(SimulationCache::statePath(folder, name, int(frame)),
                       stateFileBytes(geometry->simulation().stateFormat(), geometry->stepsAt(time), writer.bytes()));
        }
        ++report.framesWritten;
        if (progress) progress(report.framesWritten, total);
    }

    nlohmann::json manifest = {{"format", kManifestFormat},
                               {"version", kManifestVersion},
                               {"scene", scene.file.filename().string()},
                               {"scene_hash", hash},
                               {"fps", scene.settings.framesPerSecond},
                               {"frames", {{"first", frames.first}, {"last", frames.last}, {"step", frames.step}}},
                               {"geometries", nlohmann::json::object()}};
    for (const auto& [name, geometry] : geometries) {
        const Simulation& simulation = geometry->simulation();
        manifest["geometries"][name] = {{"state_format", simulation.stateFormat()},
                                        {"time_step", simulation.timeStep()},
                                        {"start_time", simulation.startTime()}};
    }
    const std::string text = manifest.dump(2) + "\n";
    std::vector<std::byte> manifestBytes;
    appendBytes(manifestBytes, text.data(), text.size());
    writeBytes(folder / kManifestName, manifestBytes);
    return report;
}

}  // namespace engine

#pragma once

// The scene graph as loaded from a scene file, and its evaluation at a time t: the one-way
// flow scene file -> Scene -> EvaluatedScene(t) -> backend.

#include <engine/animation.h>
#include <engine/api.h>
#include <engine/camera.h>
#include <engine/error.h>
#include <engine/geometry.h>
#include <engine/light.h>
#include <engine/material.h>
#include <engine/math.h>
#include <engine/properties.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace engine {

enum class PixelFilter { Box, Gaussian };

// An integrator or accelerator of the render block: "integrator": "path", or an object
// {"type": "path", "max_depth": 4} whose other keys its factory reads, like any plugin object.
struct RenderObjectChoice {
    RenderObjectChoice() = default;
    explicit RenderObjectChoice(std::string name) : type(std::move(name)) {}  // a bare name: no keys
    std::string type;
    std::optional<Properties> parameters;  // the object's keys ("type" read already); none: defaults
};

// When the camera's shutter is open during a frame ("render.shutter"), in frames relative to
// the frame's time: [0, 0.5] is a 180-degree shutter opening at the frame's time, [-0.25, 0.25]
// one centred on it. Closed (open == close, the default): nothing blurs.
struct Shutter {
    double open = 0.0;
    double close = 0.0;
    bool isOpen() const { return close > open; }
    bool operator==(const Shutter&) const = default;
};

// Image and sampling settings; the scene's "render" block, overridable from the command line.
struct RenderSettings {
    int width = 640;
    int height = 480;
    int samplesPerPixel = 16;
    RenderObjectChoice integrator{"path"};  // its max_depth and other settings are its own keys
    PixelFilter filter = PixelFilter::Gaussian;
    float filterRadius = 1.5f;         // pixels: gaussian support radius (sigma = radius / 3), box half-width
    RenderObjectChoice accelerator{"embree"};
    std::string camera;                // name of the camera to render; empty: the first
    double framesPerSecond = 24.0;
    int frameStart = 0;
    int frameEnd = 0;
    Shutter shutter;
    int motionSteps = 2;               // times over an open shutter motion is sampled at (render.motion_steps)
};

struct SceneNode {
    std::string name;
    int parent = -1;                   // index into Scene::nodes; -1 for a root
    std::vector<int> children;
    Transform transform;               // rest local transform
    TransformAnimation animation;      // may be empty
    int geometry = -1;                 // index into Scene::geometries; -1: a pure transform node
    // Material per slot of the geometry; a single entry overrides every slot. Empty: the
    // shape's own materials, else Scene::defaultMaterial.
    std::vector<std::shared_ptr<const Material>> materials;
    bool visible = true;
};

struct SceneCamera {
    std::string name;
    std::shared_ptr<const Camera> camera;
    int node = -1;                     // follows this node's world transform if >= 0
};

// The times, in seconds, at which a scene is evaluated for motion blur: `steps` evenly spaced
// from the shutter's opening to its closing. steps == 0 (the default): no motion blur.
struct ShutterSamples {
    double open = 0.0;
    double close = 0.0;
    int steps = 0;
    bool blurs() const { return steps >= 2 && close > open; }
    double time(int step) const { return open + (close - open) * step / (steps - 1); }
};

// Where a ray's time (Ray::time: 0 at the shutter's opening, 1 at its closing) falls among
// `stepCount` evenly spaced steps: the step before it and the fraction of the way to the next.
// Backends and shading interpolate linearly between those two steps, as Embree does.
struct MotionSegment {
    std::size_t step = 0;
    float fraction = 0.0f;
};
inline MotionSegment motionSegment(float shutterTime, std::size_t stepCount) {
    if (stepCount < 2) return {};
    const float s = std::clamp(shutterTime, 0.0f, 1.0f) * float(stepCount - 1);
    const std::size_t step = std::min(std::size_t(s), stepCount - 2);
    return {step, s - float(step)};
}

// One geometry placed in the world at the evaluated time.
struct Instance {
    // At the frame's time: what backends that draw one time (the OpenGL viewer) use.
    std::shared_ptr<const Shape> shape;
    glm::mat4 worldFromLocal{1.0f};
    // Over an open shutter (EvaluatedScene::shutter): the transform and the shape at each
    // sample time, or a single entry where it does not change during the shutter. Shape steps
    // share one non-zero Shape::topologyId() (a geometry whose topology changes during the
    // shutter does not deform in the blur: its one entry is `shape`). Empty when the shutter is
    // closed, and for lights, which do not move: then the frame's values hold throughout.
    std::vector<glm::mat4> worldFromLocalSteps;
    std::vector<std::shared_ptr<const Shape>> shapeSteps;
    std::vector<const Material*> materialBySlot;  // resolved; never null entries
    std::uint32_t objectId = 0;                   // node index, or a light's id for light shapes
    int lightIndex = -1;                          // >= 0 for the surface of an area light

    // What ray tracers trace over the shutter: the steps, else the frame's values.
    std::span<const glm::mat4> transformsOverShutter() const {
        return worldFromLocalSteps.empty() ? std::span<const glm::mat4>(&worldFromLocal, 1) : worldFromLocalSteps;
    }
    std::span<const std::shared_ptr<const Shape>> shapesOverShutter() const {
        return shapeSteps.empty() ? std::span<const std::shared_ptr<const Shape>>(&shape, 1) : shapeSteps;
    }
    // The transform a ray at `shutterTime` (Ray::time) sees.
    glm::mat4 worldFromLocalAt(float shutterTime) const {
        const std::span<const glm::mat4> steps = transformsOverShutter();
        if (steps.size() == 1) return steps[0];
        const MotionSegment segment = motionSegment(shutterTime, steps.size());
        return (1.0f - segment.fraction) * steps[segment.step] + segment.fraction * steps[segment.step + 1];
    }
};

struct EvaluatedScene {
    double time = 0.0;
    ShutterSamples shutter;                       // steps == 0: no motion blur
    std::vector<Instance> instances;
    std::vector<const Light*> lights;             // every light, environment included
    const Light* environment = nullptr;
    const Camera* camera = nullptr;
    glm::mat4 worldFromCamera{1.0f};
    Bounds3 bounds;                               // of every instance
    // Instances that share a Shape came from one geometry under several nodes: backends
    // build it once and instance it.
};

class ENGINE_API Scene {
public:
    std::filesystem::path file;
    RenderSettings settings;
    std::vector<SceneNode> nodes;
    std::vector<int> roots;
    std::vector<std::shared_ptr<Geometry>> geometries;
    std::vector<std::string> geometryNames;
    std::vector<std::shared_ptr<Light>> lights;
    std::shared_ptr<Environment> environment;     // may be null: black background
    std::vector<SceneCamera> cameras;
    std::shared_ptr<const Material> defaultMaterial;
    // Recoverable problems of imported files (HostServices::warn), in the order reported.
    std::vector<Diagnostic> importWarnings;

    bool isAnimated() const;
    double frameTime(int frame) const { return frame / settings.framesPerSecond; }
    int findNode(const std::string& name) const;  // -1 if absent
    glm::mat4 worldFromNode(int node, double time) const;

    // Evaluates transforms and geometry at `time` with the named camera (empty: the one in
    // settings, else the first), and at the shutter's sample times if it blurs (the instances'
    // steps). Throws engine::Error if the scene has no camera.
    EvaluatedScene evaluate(double time, const std::string& cameraName = {}, const ShutterSamples& shutter = {}) const;
};

}  // namespace engine

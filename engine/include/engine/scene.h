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

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace engine {

enum class PixelFilter { Box, Gaussian };

// Image and sampling settings; the scene's "render" block, overridable from the command line.
struct RenderSettings {
    int width = 640;
    int height = 480;
    int samplesPerPixel = 16;
    int maxDepth = 8;                  // path vertices / recursion depth
    std::string integrator = "path";
    PixelFilter filter = PixelFilter::Gaussian;
    float filterRadius = 1.5f;         // pixels: gaussian support radius (sigma = radius / 3), box half-width
    std::string accelerator = "embree";
    std::string camera;                // name of the camera to render; empty: the first
    double framesPerSecond = 24.0;
    int frameStart = 0;
    int frameEnd = 0;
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

// One geometry placed in the world at the evaluated time.
struct Instance {
    std::shared_ptr<const Shape> shape;
    glm::mat4 worldFromLocal{1.0f};
    std::vector<const Material*> materialBySlot;  // resolved; never null entries
    std::uint32_t objectId = 0;                   // node index, or a light's id for light shapes
    int lightIndex = -1;                          // >= 0 for the surface of an area light
};

struct EvaluatedScene {
    double time = 0.0;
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
    // settings, else the first). Throws engine::Error if the scene has no camera.
    EvaluatedScene evaluate(double time, const std::string& cameraName = {}) const;
};

}  // namespace engine

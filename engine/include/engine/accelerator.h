#pragma once

// The renderer asks an Accelerator for hits, never Embree directly, so that other spatial
// structures (BSP tree, octree plugins) can be selected per scene ("render.accelerator").

#include <engine/api.h>
#include <engine/geometry.h>
#include <engine/math.h>
#include <engine/registry.h>

#include <cstdint>
#include <span>
#include <string>

namespace engine {

struct EvaluatedScene;

// The nearest hit along a ray.
struct Hit {
    float t = kInfinity;
    std::uint32_t instance = 0;     // index into EvaluatedScene::instances
    std::uint32_t primitive = 0;    // triangle or procedural primitive
    glm::vec2 barycentric{0.0f};    // triangles: (u, v) weights of vertices 1 and 2
    glm::vec3 geometricNormal{0.0f};  // world space, not normalized
    ShapeHit shapeHit;              // procedural shapes: what Shape::intersect filled (local space)
};

struct AcceleratorStats {
    double buildSeconds = 0.0;
    std::size_t memoryBytes = 0;   // the structure's own memory, as far as it can tell
    std::size_t triangleCount = 0;
    // Deforming shapes (Shape::topologyId() != 0) of the last build whose BVH was refitted in
    // place, and those whose BVH was built anew (their first frame, or motion-blur steps).
    std::size_t deformingRefitted = 0;
    std::size_t deformingBuilt = 0;
    std::string description;       // e.g. "embree 3.13.5, high quality BVH"
};

class ENGINE_API Accelerator : public SceneObject {
public:
    static constexpr Category kCategory = Category::Accelerator;

    // Builds (or updates, if the same shapes come again) for an evaluated scene. The scene
    // must outlive every query.
    virtual void build(const EvaluatedScene& scene) = 0;
    // Nearest hit with ray.tMin < t < ray.tMax. Thread-safe.
    virtual bool intersect(const Ray& ray, Hit& hit) const = 0;
    // Any hit with ray.tMin < t < ray.tMax. Thread-safe.
    virtual bool occluded(const Ray& ray) const = 0;

    // Batches: exactly the answers of intersect() and occluded() for each ray, so that an
    // accelerator may trace the rays together (Embree: packets of 16). hits[i] is the nearest
    // hit of rays[i], a default Hit (t == kInfinity) if there is none; blocked[i] whether
    // rays[i] is occluded. The defaults ask one ray at a time. Thread-safe.
    virtual void intersectBatch(std::span<const Ray> rays, std::span<Hit> hits) const {
        for (std::size_t i = 0; i < rays.size(); ++i) {
            hits[i] = Hit{};
            if (!intersect(rays[i], hits[i])) hits[i] = Hit{};
        }
    }
    virtual void occludedBatch(std::span<const Ray> rays, std::span<bool> blocked) const {
        for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = occluded(rays[i]);
    }
    virtual AcceleratorStats stats() const = 0;
};

}  // namespace engine

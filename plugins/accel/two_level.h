#pragma once

// The accelerators of this plugin on one spatial index each (the kd-tree, the octree): a
// two-level structure like the Embree accelerator's (engine/src/backends/embree/), so that
// both see the same geometry in the same spaces and give the same hits.
//
// Bottom level, one index per geometry:
//  - a triangle mesh used by one instance, or deforming (Shape::topologyId() != 0), is copied
//    into world space, one vertex array per time step over the shutter (instance transforms
//    and shape steps, as Embree's flattened meshes);
//  - a mesh shared by several instances, and every procedural shape (Shape::intersect: CSG,
//    spheres, height-field tiles), is indexed once in its local space and kept across builds
//    while the same Shape comes again; its instances carry their transforms.
// Top level: one index over the instances' world boxes (the union over the shutter's steps).
//
// Motion: a ray at Ray::time sees the vertices and the transforms linearly interpolated
// between the two steps around it (engine::motionSegment), as Embree does; the boxes the
// indices hold cover every step, which bounds the interpolated geometry too (each point moves
// on a segment between its positions at two steps). A kd-tree cannot be refitted, so deforming
// meshes are indexed anew at each build (AcceleratorStats::deformingBuilt).
//
// Queries are const and keep no state beyond their own mailbox (RecentlyTested): thread-safe.
// Builds are serial and sorts are total, so the structure, and so the hit chosen among equal
// distances, is the same for any thread count.

#include <engine/accelerator.h>
#include <engine/geometry.h>
#include <engine/scene.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace accel {

using ShapeSteps = std::span<const std::shared_ptr<const engine::Shape>>;
using TransformSteps = std::span<const glm::mat4>;

// A triangle as the Möller-Trumbore test wants it.
struct PackedTriangle {
    glm::vec3 p0, edge1, edge2;  // edges to vertices 1 and 2
};

// Möller and Trumbore 1997, two-sided: the distance and the weights (u, v) of vertices 1 and 2
// if the ray meets the triangle with tMin < t < tMax.
inline bool intersectTriangle(const PackedTriangle& triangle, const engine::Ray& ray, float tMax, float& t, glm::vec2& uv) {
    const glm::vec3 p = glm::cross(ray.direction, triangle.edge2);
    const float determinant = glm::dot(triangle.edge1, p);
    if (determinant == 0.0f) return false;
    const float inverse = 1.0f / determinant;
    const glm::vec3 s = ray.origin - triangle.p0;
    const float u = glm::dot(s, p) * inverse;
    if (!(u >= 0.0f && u <= 1.0f)) return false;
    const glm::vec3 q = glm::cross(s, triangle.edge1);
    const float v = glm::dot(ray.direction, q) * inverse;
    if (!(v >= 0.0f && u + v <= 1.0f)) return false;
    t = glm::dot(triangle.edge2, q) * inverse;
    if (!(t > ray.tMin && t < tMax)) return false;
    uv = {u, v};
    return true;
}

// The last few primitives a query tested (a mailbox local to one query, so thread-safe): a
// primitive lies in every leaf its box overlaps, and testing it again for the same ray finds
// nothing new, since the interval searched only shrinks.
class RecentlyTested {
public:
    // True if `id` was among the last kSize tested; else remembers it.
    bool check(std::uint32_t id) {
        for (std::uint32_t i = 0; i < kSize; ++i)
            if (ids_[i] == id) return true;
        ids_[next_++ % kSize] = id;
        return false;
    }

private:
    static constexpr std::uint32_t kSize = 8;
    std::uint32_t ids_[kSize] = {~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u};
    std::uint32_t next_ = 0;
};

// What one index holds: triangles or a procedural shape's primitives. Hits have local-space
// normals; ray.tMax is the nearest hit so far.
class IndexedGeometry {
public:
    virtual ~IndexedGeometry() = default;
    virtual bool intersect(const engine::Ray& ray, engine::Hit& hit) const = 0;
    virtual bool occluded(const engine::Ray& ray) const = 0;
    virtual engine::Bounds3 bounds() const = 0;
    virtual std::size_t memoryBytes() const = 0;
};

template <class Index>
class TriangleGeometry final : public IndexedGeometry {
public:
    // The mesh of shapes[step] placed by transforms[step] (no transforms: local space); a
    // single entry holds for every step.
    TriangleGeometry(ShapeSteps shapes, TransformSteps transforms, const typename Index::Parameters& parameters) {
        const engine::TriangleMesh& mesh = *shapes[0]->triangles();
        steps_ = std::max(shapes.size(), transforms.size());
        triangleCount_ = mesh.triangleCount();
        triangles_.resize(steps_ * triangleCount_);
        std::vector<engine::Bounds3> boxes(triangleCount_);
        std::vector<glm::vec3> positions;
        for (std::size_t step = 0; step < steps_; ++step) {
            const engine::TriangleMesh& stepMesh = *shapes[std::min(step, shapes.size() - 1)]->triangles();
            positions = stepMesh.positions;
            if (!transforms.empty()) {
                const glm::mat4& m = transforms[std::min(step, transforms.size() - 1)];
                for (glm::vec3& p : positions) p = glm::vec3(m * glm::vec4(p, 1.0f));
            }
            for (std::size_t i = 0; i < triangleCount_; ++i) {
                const glm::vec3 &a = positions[mesh.indices[3 * i]], &b = positions[mesh.indices[3 * i + 1]],
                                &c = positions[mesh.indices[3 * i + 2]];
                triangles_[step * triangleCount_ + i] = {a, b - a, c - a};
                boxes[i].extend(a);
                boxes[i].extend(b);
                boxes[i].extend(c);
            }
        }
        for (const engine::Bounds3& box : boxes) bounds_.extend(box);
        index_.build(boxes, parameters);
    }

    bool intersect(const engine::Ray& ray, engine::Hit& hit) const override {
        float nearest = ray.tMax;
        bool found = false;
        RecentlyTested tested;
        const engine::MotionSegment segment = engine::motionSegment(ray.time, steps_);
        index_.traverse(ray, ray.tMin, ray.tMax, [&](std::span<const std::uint32_t> primitives) {
            for (const std::uint32_t primitive : primitives) {
                float t;
                glm::vec2 uv;
                if (tested.check(primitive) || !intersectTriangle(triangleAt(primitive, segment), ray, nearest, t, uv)) continue;
                nearest = t;
                hit.primitive = primitive;
                hit.barycentric = uv;
                found = true;
            }
            return nearest;
        });
        if (found) {
            const PackedTriangle triangle = triangleAt(hit.primitive, segment);
            hit.t = nearest;
            hit.geometricNormal = glm::cross(triangle.edge1, triangle.edge2);
        }
        return found;
    }

    bool occluded(const engine::Ray& ray) const override {
        bool blocked = false;
        RecentlyTested tested;
        const engine::MotionSegment segment = engine::motionSegment(ray.time, steps_);
        index_.traverse(ray, ray.tMin, ray.tMax, [&](std::span<const std::uint32_t> primitives) {
            float t;
            glm::vec2 uv;
            for (const std::uint32_t primitive : primitives)
                if (!tested.check(primitive) && intersectTriangle(triangleAt(primitive, segment), ray, ray.tMax, t, uv)) {
                    blocked = true;
                    return -engine::kInfinity;
                }
            return ray.tMax;
        });
        return blocked;
    }

    engine::Bounds3 bounds() const override { return bounds_; }
    std::size_t memoryBytes() const override { return index_.memoryBytes() + triangles_.capacity() * sizeof(PackedTriangle); }

private:
    PackedTriangle triangleAt(std::uint32_t primitive, engine::MotionSegment segment) const {
        const PackedTriangle& a = triangles_[segment.step * triangleCount_ + primitive];
        if (steps_ == 1) return a;
        const PackedTriangle& b = triangles_[(segment.step + 1) * triangleCount_ + primitive];
        const float f = segment.fraction;
        return {glm::mix(a.p0, b.p0, f), glm::mix(a.edge1, b.edge1, f), glm::mix(a.edge2, b.edge2, f)};
    }

    std::size_t steps_ = 1;
    std::size_t triangleCount_ = 0;
    std::vector<PackedTriangle> triangles_;  // step-major
    engine::Bounds3 bounds_;
    Index index_;
};

// A procedural shape's primitives in its local space, tested by Shape::intersect.
template <class Index>
class ProceduralGeometry final : public IndexedGeometry {
public:
    ProceduralGeometry(const engine::Shape& shape, const typename Index::Parameters& parameters) : shape_(shape) {
        std::vector<engine::Bounds3> boxes(shape.primitiveCount());
        for (std::uint32_t primitive = 0; primitive < boxes.size(); ++primitive) {
            boxes[primitive] = shape.primitiveBounds(primitive);
            bounds_.extend(boxes[primitive]);
        }
        index_.build(boxes, parameters);
    }

    bool intersect(const engine::Ray& ray, engine::Hit& hit) const override {
        engine::Ray query = ray;
        bool found = false;
        RecentlyTested tested;
        index_.traverse(ray, ray.tMin, ray.tMax, [&](std::span<const std::uint32_t> primitives) {
            for (const std::uint32_t primitive : primitives) {
                engine::ShapeHit shapeHit;
                if (tested.check(primitive) || !shape_.intersect(query, primitive, shapeHit) || !(shapeHit.t > ray.tMin && shapeHit.t < query.tMax)) continue;
                query.tMax = shapeHit.t;
                hit.primitive = primitive;
                hit.shapeHit = shapeHit;
                found = true;
            }
            return query.tMax;
        });
        if (found) {
            hit.t = hit.shapeHit.t;
            hit.barycentric = hit.shapeHit.uv;
            hit.geometricNormal = hit.shapeHit.geometricNormal;
        }
        return found;
    }

    bool occluded(const engine::Ray& ray) const override {
        bool blocked = false;
        RecentlyTested tested;
        index_.traverse(ray, ray.tMin, ray.tMax, [&](std::span<const std::uint32_t> primitives) {
            for (const std::uint32_t primitive : primitives)
                if (!tested.check(primitive) && shape_.occluded(ray, primitive)) {
                    blocked = true;
                    return -engine::kInfinity;
                }
            return ray.tMax;
        });
        return blocked;
    }

    engine::Bounds3 bounds() const override { return bounds_; }
    std::size_t memoryBytes() const override { return index_.memoryBytes(); }

private:
    const engine::Shape& shape_;  // the cache entry holding this keeps the shape alive
    engine::Bounds3 bounds_;
    Index index_;
};

template <class Index>
class TwoLevelAccelerator final : public engine::Accelerator {
public:
    using Parameters = typename Index::Parameters;

    TwoLevelAccelerator(const Parameters& parameters, std::string description)
        : parameters_(parameters), description_(std::move(description)) {}

    void build(const engine::EvaluatedScene& scene) override {
        const auto start = std::chrono::steady_clock::now();
        placements_.clear();
        worldGeometries_.clear();
        triangleCount_ = deformingBuilt_ = 0;
        std::unordered_map<const engine::Shape*, int> uses;
        for (const engine::Instance& instance : scene.instances) ++uses[instance.shapesOverShutter()[0].get()];

        std::unordered_map<const engine::Shape*, CachedGeometry> kept;
        std::vector<engine::Bounds3> boxes;
        for (std::uint32_t index = 0; index < scene.instances.size(); ++index) {
            const engine::Instance& instance = scene.instances[index];
            const ShapeSteps shapes = instance.shapesOverShutter();
            const TransformSteps transforms = instance.transformsOverShutter();
            const engine::Shape& shape = *shapes[0];
            const engine::TriangleMesh* mesh = shape.triangles();
            if (mesh) triangleCount_ += mesh->triangleCount();
            Placement placement;
            placement.instance = index;
            if (mesh && (uses[&shape] == 1 || shape.topologyId() != 0)) {
                worldGeometries_.push_back(std::make_unique<TriangleGeometry<Index>>(shapes, transforms, parameters_));
                placement.geometry = worldGeometries_.back().get();
                if (shape.topologyId() != 0) ++deformingBuilt_;
            } else {
                placement.geometry = localGeometry(shapes[0], kept);
                placement.worldFromLocal.assign(transforms.begin(), transforms.end());
                placement.localFromWorld = glm::inverse(transforms[0]);
            }
            engine::Bounds3 box;
            if (placement.worldFromLocal.empty()) box = placement.geometry->bounds();
            for (const glm::mat4& m : placement.worldFromLocal) box.extend(placement.geometry->bounds().transformed(m));
            boxes.push_back(box);
            placements_.push_back(std::move(placement));
        }
        cache_ = std::move(kept);  // shapes no longer in the scene go
        top_.build(boxes, parameters_);
        buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    bool intersect(const engine::Ray& ray, engine::Hit& hit) const override {
        float nearest = ray.tMax;
        bool found = false;
        RecentlyTested tested;
        top_.traverse(ray, ray.tMin, ray.tMax, [&](std::span<const std::uint32_t> candidates) {
            for (const std::uint32_t candidate : candidates) {
                if (tested.check(candidate)) continue;
                const Placement& placement = placements_[candidate];
                glm::mat4 localFromWorld;
                engine::Ray local = placement.toLocal(ray, localFromWorld);
                local.tMax = nearest;
                engine::Hit candidateHit;
                if (!placement.geometry->intersect(local, candidateHit)) continue;
                hit = candidateHit;
                hit.instance = placement.instance;
                if (!placement.worldFromLocal.empty())
                    hit.geometricNormal = glm::transpose(glm::mat3(localFromWorld)) * hit.geometricNormal;
                nearest = hit.t;
                found = true;
            }
            return nearest;
        });
        return found;
    }

    bool occluded(const engine::Ray& ray) const override {
        bool blocked = false;
        RecentlyTested tested;
        top_.traverse(ray, ray.tMin, ray.tMax, [&](std::span<const std::uint32_t> candidates) {
            for (const std::uint32_t candidate : candidates) {
                if (tested.check(candidate)) continue;
                const Placement& placement = placements_[candidate];
                glm::mat4 localFromWorld;
                if (placement.geometry->occluded(placement.toLocal(ray, localFromWorld))) {
                    blocked = true;
                    return -engine::kInfinity;
                }
            }
            return ray.tMax;
        });
        return blocked;
    }

    engine::AcceleratorStats stats() const override {
        engine::AcceleratorStats s;
        s.buildSeconds = buildSeconds_;
        s.memoryBytes = top_.memoryBytes() + placements_.capacity() * sizeof(Placement);
        for (const Placement& placement : placements_) s.memoryBytes += placement.worldFromLocal.capacity() * sizeof(glm::mat4);
        for (const auto& geometry : worldGeometries_) s.memoryBytes += geometry->memoryBytes();
        for (const auto& [shape, cached] : cache_) s.memoryBytes += cached.geometry->memoryBytes();
        s.triangleCount = triangleCount_;
        s.deformingBuilt = deformingBuilt_;
        s.description = description_;
        return s;
    }

private:
    struct Placement {
        const IndexedGeometry* geometry = nullptr;
        std::uint32_t instance = 0;
        std::vector<glm::mat4> worldFromLocal;  // empty: the geometry is in world space
        glm::mat4 localFromWorld{1.0f};         // of a single step

        // The ray in the geometry's space; localFromWorld is set where the transform applies.
        engine::Ray toLocal(const engine::Ray& ray, glm::mat4& localFromWorldAtTime) const {
            if (worldFromLocal.empty()) return ray;
            if (worldFromLocal.size() == 1) {
                localFromWorldAtTime = localFromWorld;
            } else {
                const engine::MotionSegment segment = engine::motionSegment(ray.time, worldFromLocal.size());
                localFromWorldAtTime = glm::inverse((1.0f - segment.fraction) * worldFromLocal[segment.step] +
                                                    segment.fraction * worldFromLocal[segment.step + 1]);
            }
            engine::Ray local = ray;
            local.origin = glm::vec3(localFromWorldAtTime * glm::vec4(ray.origin, 1.0f));
            local.direction = glm::mat3(localFromWorldAtTime) * ray.direction;
            return local;
        }
    };
    struct CachedGeometry {
        std::shared_ptr<const engine::Shape> shape;  // keeps the key's address from being reused
        std::unique_ptr<IndexedGeometry> geometry;
    };

    const IndexedGeometry* localGeometry(const std::shared_ptr<const engine::Shape>& shape,
                                         std::unordered_map<const engine::Shape*, CachedGeometry>& kept) {
        if (auto it = kept.find(shape.get()); it != kept.end()) return it->second.geometry.get();
        CachedGeometry cached;
        if (auto it = cache_.find(shape.get()); it != cache_.end()) {
            cached = std::move(it->second);
        } else {
            cached.shape = shape;
            if (shape->triangles())
                cached.geometry = std::make_unique<TriangleGeometry<Index>>(ShapeSteps(&shape, 1), TransformSteps(), parameters_);
            else
                cached.geometry = std::make_unique<ProceduralGeometry<Index>>(*shape, parameters_);
        }
        return kept.emplace(shape.get(), std::move(cached)).first->second.geometry.get();
    }

    Parameters parameters_;
    std::string description_;
    Index top_;
    std::vector<Placement> placements_;
    std::vector<std::unique_ptr<IndexedGeometry>> worldGeometries_;
    std::unordered_map<const engine::Shape*, CachedGeometry> cache_;
    std::size_t triangleCount_ = 0;
    std::size_t deformingBuilt_ = 0;
    double buildSeconds_ = 0.0;
};

}  // namespace accel

// The Embree 3 accelerator: the only file of the engine that includes Embree.
//
// Triangle shapes used by a single instance are copied into the top-level scene in world
// space (a flat BVH is the fastest Embree can trace); shapes shared by several instances get
// a scene of their own, instanced with RTC_GEOMETRY_TYPE_INSTANCE. Procedural shapes always go
// through an instance, so that their intersect callbacks see rays in the shape's local space.
// Static scenes use RTC_BUILD_QUALITY_HIGH (an SAH BVH with spatial splits for triangles).
//
// Deforming meshes (Shape::topologyId() != 0) get a scene of their own, kept per topology id
// across builds: the next frame's positions are written into its vertex buffers in place and
// Embree refits its BVH (a dynamic two-level scene of RTC_BUILD_QUALITY_LOW whose geometry
// has RTC_BUILD_QUALITY_REFIT) instead of building a new one.
//
// Motion blur: an instance that moves or deforms during the shutter gets one Embree time step
// per sample time (Instance::transformsOverShutter, shapesOverShutter): instance transforms per
// step, and a vertex buffer per step. Embree maps Ray::time in [0, 1] over the steps. Embree
// refits only geometry of one time step, so a deforming mesh with several steps keeps its
// buffers but has its BVH rebuilt.

#include "builtins.h"

#include <engine/accelerator.h>
#include <engine/scene.h>

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <span>
#include <unordered_map>
#include <utility>

namespace engine {
namespace {

// Embree passes this through rtcIntersect1 and the packet calls to the user-geometry callbacks,
// which store the full ShapeHit of an accepted procedural hit in hits[ray id]. A hit on a ray
// that reaches a callback without the id it was given (Embree's ray-stream path, which serves
// packet widths the CPU has no kernels for, does not keep ids) sets lostHit instead of
// writing. Embree 3.13.5 may also pass the padding lanes of a partly valid packet to the
// callbacks as valid (seen on a render region 1 pixel wide), so padding rays are empty
// (tnear > tfar): they never hit.
struct EngineIntersectContext {
    RTCIntersectContext embree;
    Hit* hits;
    unsigned hitCount = 0;
    bool lostHit = false;
};

// What fills the lanes of a packet beyond its rays: a ray no traversal can hit anything on.
Ray paddingRay() {
    Ray ray;
    ray.tMin = 1.0f;
    ray.tMax = 0.0f;
    return ray;
}

// Embree calls this from C code, where no exception may pass: keep the first message and
// throw it once the Embree call has returned.
void recordDeviceError(void* user, RTCError code, const char* message) {
    auto* first = static_cast<std::string*>(user);
    if (code != RTC_ERROR_NONE && first->empty())
        *first = "embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
}

bool reportMemory(void* user, ssize_t bytes, bool) {
    static_cast<std::atomic<std::int64_t>*>(user)->fetch_add(bytes, std::memory_order_relaxed);
    return true;
}

void proceduralBounds(const RTCBoundsFunctionArguments* args) {
    const Shape* shape = static_cast<const Shape*>(args->geometryUserPtr);
    const Bounds3 b = shape->primitiveBounds(args->primID);
    *args->bounds_o = {b.lower.x, b.lower.y, b.lower.z, 0.0f, b.upper.x, b.upper.y, b.upper.z, 0.0f};
}

// The callbacks serve single rays (N = 1) and packets (N = 4, 8 or 16: the valid lanes).
Ray rayOfLane(RTCRayN* rays, unsigned n, unsigned i) {
    return {{RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i)},
            {RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)},
            RTCRayN_tnear(rays, n, i), RTCRayN_tfar(rays, n, i), RTCRayN_time(rays, n, i)};
}

void proceduralIntersect(const RTCIntersectFunctionNArguments* args) {
    const Shape* shape = static_cast<const Shape*>(args->geometryUserPtr);
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        if (!args->valid[i]) continue;
        const Ray ray = rayOfLane(rays, args->N, i);
        ShapeHit hit;
        if (!shape->intersect(ray, args->primID, hit) || !(hit.t > ray.tMin && hit.t < ray.tMax)) continue;
        RTCRayN_tfar(rays, args->N, i) = hit.t;
        RTCHitN_Ng_x(hits, args->N, i) = hit.geometricNormal.x;
        RTCHitN_Ng_y(hits, args->N, i) = hit.geometricNormal.y;
        RTCHitN_Ng_z(hits, args->N, i) = hit.geometricNormal.z;
        RTCHitN_u(hits, args->N, i) = hit.uv.x;
        RTCHitN_v(hits, args->N, i) = hit.uv.y;
        RTCHitN_primID(hits, args->N, i) = args->primID;
        RTCHitN_geomID(hits, args->N, i) = args->geomID;
        for (unsigned level = 0; level < RTC_MAX_INSTANCE_LEVEL_COUNT; ++level)
            RTCHitN_instID(hits, args->N, i, level) = args->context->instID[level];
        auto* context = reinterpret_cast<EngineIntersectContext*>(args->context);
        const unsigned id = RTCRayN_id(rays, args->N, i);
        if (id < context->hitCount) context->hits[id].shapeHit = hit;
        else context->lostHit = true;
    }
}

void proceduralOccluded(const RTCOccludedFunctionNArguments* args) {
    const Shape* shape = static_cast<const Shape*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i)
        if (args->valid[i] && shape->occluded(rayOfLane(args->ray, args->N, i), args->primID))
            RTCRayN_tfar(args->ray, args->N, i) = -kInfinity;
}

// Embree's packet types and calls by width.
template <int K>
struct EmbreePacket;
template <>
struct EmbreePacket<4> {
    using RayHit = RTCRayHit4;
    using Ray = RTCRay4;
    static constexpr auto intersect = rtcIntersect4;
    static constexpr auto occluded = rtcOccluded4;
};
template <>
struct EmbreePacket<8> {
    using RayHit = RTCRayHit8;
    using Ray = RTCRay8;
    static constexpr auto intersect = rtcIntersect8;
    static constexpr auto occluded = rtcOccluded8;
};
template <>
struct EmbreePacket<16> {
    using RayHit = RTCRayHit16;
    using Ray = RTCRay16;
    static constexpr auto intersect = rtcIntersect16;
    static constexpr auto occluded = rtcOccluded16;
};

using ShapeSteps = std::span<const std::shared_ptr<const Shape>>;
using TransformSteps = std::span<const glm::mat4>;

class EmbreeAccelerator final : public Accelerator {
public:
    EmbreeAccelerator() {
        device_ = rtcNewDevice("threads=0");  // Embree's builder shares TBB's pool with the renderer
        if (!device_) throw Error("cannot create the Embree device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
        rtcSetDeviceErrorFunction(device_, recordDeviceError, &deviceError_);
        rtcSetDeviceMemoryMonitorFunction(device_, reportMemory, &memoryBytes_);
        // The widest packets this CPU has kernels for (16: AVX-512, 8: AVX2, 4: SSE); other
        // widths would go through Embree's slower ray-stream path.
        const auto native = [this](RTCDeviceProperty property) { return rtcGetDeviceProperty(device_, property) != 0; };
        packetWidth_ = native(RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)  ? 16
                       : native(RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) ? 8
                       : native(RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED) ? 4
                                                                           : 1;
    }
    ~EmbreeAccelerator() override {
        releaseScenes();
        for (auto& [shape, cached] : shapeScenes_) rtcReleaseScene(cached.scene);
        for (auto& [topology, deforming] : deformingScenes_) rtcReleaseScene(deforming.scene);
        rtcReleaseDevice(device_);
    }

    void build(const EvaluatedScene& scene) override {
        const auto start = std::chrono::steady_clock::now();
        releaseScenes();
        top_ = rtcNewScene(device_);
        rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_HIGH);

        std::unordered_map<const Shape*, int> uses;
        for (const Instance& instance : scene.instances) ++uses[instance.shapesOverShutter()[0].get()];

        instanceOfGeometry_.clear();
        triangleCount_ = 0;
        deformingRefitted_ = deformingBuilt_ = 0;
        std::unordered_map<const Shape*, ShapeScene> keptScenes;
        std::unordered_map<std::uint64_t, DeformingScene> keptDeforming;
        // The one shape each topology id stands for in this build. Another shape with the same
        // id (a geometry evaluated once per node) is flattened like an unshared mesh.
        std::unordered_map<std::uint64_t, const Shape*> shapeOfTopology;
        for (std::uint32_t index = 0; index < scene.instances.size(); ++index) {
            const Instance& instance = scene.instances[index];
            const ShapeSteps shapes = instance.shapesOverShutter();
            const TransformSteps transforms = instance.transformsOverShutter();
            const Shape* shape = shapes[0].get();
            const TriangleMesh* mesh = shape->triangles();
            if (mesh) triangleCount_ += mesh->triangleCount();
            const std::uint64_t topology = mesh ? shape->topologyId() : 0;
            unsigned geomID;
            if (topology != 0 && shapeOfTopology.try_emplace(topology, shape).first->second == shape) {
                geomID = attachInstance(deformingScene(topology, shapes, keptDeforming), transforms);
            } else if (mesh && (uses[shape] == 1 || topology != 0)) {
                geomID = attachWorldTriangles(shapes, transforms);
            } else {
                const ShapeScene local = sceneForShape(shapes[0]);
                keptScenes[shape] = local;
                geomID = attachInstance(local.scene, transforms);
            }
            if (instanceOfGeometry_.size() <= geomID) instanceOfGeometry_.resize(geomID + 1);
            instanceOfGeometry_[geomID] = index;
        }
        // Scenes of shapes and topologies no longer in use are released; the others carry over
        // to the next frame.
        for (auto& [shape, cached] : shapeScenes_)
            if (!keptScenes.count(shape)) rtcReleaseScene(cached.scene);
        shapeScenes_ = std::move(keptScenes);
        for (auto& [topology, deforming] : deformingScenes_) rtcReleaseScene(deforming.scene);
        deformingScenes_ = std::move(keptDeforming);

        rtcCommitScene(top_);
        if (!deviceError_.empty()) throw Error(std::exchange(deviceError_, {}));
        buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    bool intersect(const Ray& ray, Hit& hit) const override {
        EngineIntersectContext context;
        rtcInitIntersectContext(&context.embree);
        context.hits = &hit;
        context.hitCount = 1;
        RTCRayHit rayHit;
        setRay(ray, rayHit.ray);
        rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rayHit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(top_, &context.embree, &rayHit);
        if (rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        readHit(reinterpret_cast<RTCRayHitN*>(&rayHit), 1, 0, hit);
        return true;
    }

    bool occluded(const Ray& ray) const override {
        EngineIntersectContext context;
        rtcInitIntersectContext(&context.embree);
        context.hits = nullptr;  // occlusion callbacks store no hit
        RTCRay r;
        setRay(ray, r);
        rtcOccluded1(top_, &context.embree, &r);
        return r.tfar < 0.0f;
    }

    // Packets of the CPU's native width (the last one partly valid), for camera rays and
    // bounces alike: where a packet's rays part, Embree's hybrid traversal goes on with them one
    // by one, and on the Cornell box packets for the bounces too saved 13% of the render's
    // processor time. The packets give the single-ray answers bit for bit (tests/accel).
    // The context keeps its default flags: with RTC_INTERSECT_CONTEXT_FLAG_COHERENT, Embree
    // 3.13.5 rounded some hit distances differently and rtcOccluded16 never returned on scenes
    // with instances.
    void intersectBatch(std::span<const Ray> rays, std::span<Hit> hits) const override {
        switch (packetWidth_) {
            case 16: return intersectPackets<16>(rays, hits);
            case 8: return intersectPackets<8>(rays, hits);
            case 4: return intersectPackets<4>(rays, hits);
            default:
                for (std::size_t i = 0; i < rays.size(); ++i) intersectAlone(rays[i], hits[i]);
        }
    }

    void occludedBatch(std::span<const Ray> rays, std::span<bool> blocked) const override {
        switch (packetWidth_) {
            case 16: return occludedPackets<16>(rays, blocked);
            case 8: return occludedPackets<8>(rays, blocked);
            case 4: return occludedPackets<4>(rays, blocked);
            default:
                for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = occluded(rays[i]);
        }
    }

    AcceleratorStats stats() const override {
        AcceleratorStats s;
        s.buildSeconds = buildSeconds_;
        s.memoryBytes = std::size_t(std::max<std::int64_t>(0, memoryBytes_.load()));
        s.triangleCount = triangleCount_;
        s.deformingRefitted = deformingRefitted_;
        s.deformingBuilt = deformingBuilt_;
        s.description = "embree " + std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
                        std::to_string(RTC_VERSION_PATCH) + ", high-quality BVH, packets of " + std::to_string(packetWidth_);
        return s;
    }

private:
    // A shared shape's own scene, kept from build to build while instances use it. The entry
    // holds the shape: keyed by address, it must keep that address from being reused by a new
    // shape in a later frame, which would find this scene and its stale BVH.
    struct ShapeScene {
        std::shared_ptr<const Shape> shape;
        RTCScene scene = nullptr;
    };
    // A deforming mesh's own scene and its one triangle geometry (owned by the scene).
    struct DeformingScene {
        RTCScene scene = nullptr;
        RTCGeometry geometry = nullptr;
        std::size_t timeSteps = 0;
        std::size_t vertexCount = 0;
    };

    void intersectAlone(const Ray& ray, Hit& hit) const {
        hit = Hit{};
        intersect(ray, hit);
    }

    template <int K>
    void intersectPackets(std::span<const Ray> rays, std::span<Hit> hits) const {
        using Packet = EmbreePacket<K>;
        for (std::size_t first = 0; first < rays.size(); first += K) {
            const std::size_t count = std::min(std::size_t(K), rays.size() - first);
            EngineIntersectContext context;
            rtcInitIntersectContext(&context.embree);
            context.hits = &hits[first];
            context.hitCount = unsigned(count);
            alignas(64) int valid[K];
            alignas(64) typename Packet::RayHit packet;
            RTCRayHitN* lanes = reinterpret_cast<RTCRayHitN*>(&packet);
            for (unsigned i = 0; i < unsigned(K); ++i) {
                valid[i] = i < count ? -1 : 0;
                setLane(i < count ? rays[first + i] : paddingRay(), RTCRayHitN_RayN(lanes, K), i, K);
                packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
            }
            for (std::size_t i = 0; i < count; ++i) hits[first + i] = Hit{};
            Packet::intersect(valid, top_, &context.embree, &packet);
            if (context.lostHit) {
                // Never seen with native widths; the single-ray calls give the same answers.
                for (std::size_t i = 0; i < count; ++i) intersectAlone(rays[first + i], hits[first + i]);
                continue;
            }
            for (unsigned i = 0; i < count; ++i)
                if (packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) readHit(lanes, K, i, hits[first + i]);
        }
    }

    template <int K>
    void occludedPackets(std::span<const Ray> rays, std::span<bool> blocked) const {
        using Packet = EmbreePacket<K>;
        for (std::size_t first = 0; first < rays.size(); first += K) {
            const std::size_t count = std::min(std::size_t(K), rays.size() - first);
            EngineIntersectContext context;
            rtcInitIntersectContext(&context.embree);
            context.hits = nullptr;  // occlusion callbacks store no hit
            alignas(64) int valid[K];
            alignas(64) typename Packet::Ray packet;
            for (unsigned i = 0; i < unsigned(K); ++i) {
                valid[i] = i < count ? -1 : 0;
                setLane(i < count ? rays[first + i] : paddingRay(), reinterpret_cast<RTCRayN*>(&packet), i, K);
            }
            Packet::occluded(valid, top_, &context.embree, &packet);
            for (std::size_t i = 0; i < count; ++i) blocked[first + i] = packet.tfar[i] < 0.0f;
        }
    }

    static void setRay(const Ray& ray, RTCRay& r) { setLane(ray, reinterpret_cast<RTCRayN*>(&r), 0, 1); }

    // Lane i of a packet of n rays (n = 1: a single RTCRay); the id is the lane, the index of
    // its Hit for the user-geometry callbacks.
    static void setLane(const Ray& ray, RTCRayN* rays, unsigned i, unsigned n) {
        RTCRayN_org_x(rays, n, i) = ray.origin.x;
        RTCRayN_org_y(rays, n, i) = ray.origin.y;
        RTCRayN_org_z(rays, n, i) = ray.origin.z;
        RTCRayN_dir_x(rays, n, i) = ray.direction.x;
        RTCRayN_dir_y(rays, n, i) = ray.direction.y;
        RTCRayN_dir_z(rays, n, i) = ray.direction.z;
        RTCRayN_tnear(rays, n, i) = ray.tMin;
        RTCRayN_tfar(rays, n, i) = ray.tMax;
        RTCRayN_time(rays, n, i) = ray.time;
        RTCRayN_mask(rays, n, i) = 0xFFFFFFFFu;
        RTCRayN_id(rays, n, i) = n == 1 ? 0 : i;
        RTCRayN_flags(rays, n, i) = 0;
    }

    // The hit of lane i into `hit`, whose shapeHit a user-geometry callback may have filled.
    void readHit(RTCRayHitN* rayHits, unsigned n, unsigned i, Hit& hit) const {
        RTCRayN* rays = RTCRayHitN_RayN(rayHits, n);
        RTCHitN* hits = RTCRayHitN_HitN(rayHits, n);
        const unsigned instance = RTCHitN_instID(hits, n, i, 0);
        const unsigned topID = instance != RTC_INVALID_GEOMETRY_ID ? instance : RTCHitN_geomID(hits, n, i);
        hit.t = RTCRayN_tfar(rays, n, i);
        hit.instance = instanceOfGeometry_[topID];
        hit.primitive = RTCHitN_primID(hits, n, i);
        hit.barycentric = {RTCHitN_u(hits, n, i), RTCHitN_v(hits, n, i)};
        hit.geometricNormal = {RTCHitN_Ng_x(hits, n, i), RTCHitN_Ng_y(hits, n, i), RTCHitN_Ng_z(hits, n, i)};
    }

    static void writeVertices(void* buffer, const TriangleMesh& mesh, const glm::mat4* worldFromLocal) {
        auto* vertices = static_cast<float*>(buffer);
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::vec3 p = worldFromLocal ? glm::vec3(*worldFromLocal * glm::vec4(mesh.positions[i], 1.0f)) : mesh.positions[i];
            std::memcpy(vertices + 3 * i, &p, sizeof(p));
        }
    }

    // The mesh of shapes[step] placed by transforms[step] (no transforms: local space), one
    // vertex buffer per time step; where shapes or transforms have a single entry, it holds
    // for every step.
    RTCGeometry newTriangles(ShapeSteps shapes, TransformSteps transforms, RTCBuildQuality quality) {
        const std::size_t steps = std::max(shapes.size(), transforms.size());
        const TriangleMesh& mesh = *shapes[0]->triangles();
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryTimeStepCount(geometry, unsigned(steps));
        for (std::size_t step = 0; step < steps; ++step) {
            void* vertices = rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, unsigned(step), RTC_FORMAT_FLOAT3,
                                                     3 * sizeof(float), mesh.positions.size());
            writeVertices(vertices, *shapes[std::min(step, shapes.size() - 1)]->triangles(),
                          transforms.empty() ? nullptr : &transforms[std::min(step, transforms.size() - 1)]);
        }
        auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                            3 * sizeof(std::uint32_t), mesh.triangleCount()));
        std::memcpy(indices, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
        rtcSetGeometryBuildQuality(geometry, quality);
        rtcCommitGeometry(geometry);
        return geometry;
    }

    static unsigned attach(RTCScene target, RTCGeometry geometry) {
        const unsigned id = rtcAttachGeometry(target, geometry);
        rtcReleaseGeometry(geometry);  // the scene holds it now
        return id;
    }

    unsigned attachWorldTriangles(ShapeSteps shapes, TransformSteps worldFromLocal) {
        return attach(top_, newTriangles(shapes, worldFromLocal, RTC_BUILD_QUALITY_HIGH));
    }

    ShapeScene sceneForShape(const std::shared_ptr<const Shape>& shape) {
        if (auto it = shapeScenes_.find(shape.get()); it != shapeScenes_.end()) return it->second;
        RTCScene local = rtcNewScene(device_);
        rtcSetSceneBuildQuality(local, RTC_BUILD_QUALITY_HIGH);
        if (shape->triangles()) {
            attach(local, newTriangles(ShapeSteps(&shape, 1), {}, RTC_BUILD_QUALITY_HIGH));
        } else {
            RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
            rtcSetGeometryUserPrimitiveCount(geometry, shape->primitiveCount());
            rtcSetGeometryUserData(geometry, const_cast<Shape*>(shape.get()));
            rtcSetGeometryBoundsFunction(geometry, proceduralBounds, nullptr);
            rtcSetGeometryIntersectFunction(geometry, proceduralIntersect);
            rtcSetGeometryOccludedFunction(geometry, proceduralOccluded);
            rtcCommitGeometry(geometry);
            attach(local, geometry);
        }
        rtcCommitScene(local);
        const ShapeScene entry{shape, local};  // owns the one reference; released when the shape goes
        shapeScenes_[shape.get()] = entry;
        return entry;
    }

    // The scene of the deforming mesh `topology`, in local space: last build's, with these
    // shapes' positions written into its vertex buffers and its BVH refitted, if the topology
    // and the number of time steps are the same; else a new one.
    RTCScene deformingScene(std::uint64_t topology, ShapeSteps shapes,
                            std::unordered_map<std::uint64_t, DeformingScene>& kept) {
        if (auto it = kept.find(topology); it != kept.end()) return it->second.scene;  // several instances of it
        const std::size_t vertexCount = shapes[0]->triangles()->positions.size();
        auto previous = deformingScenes_.extract(topology);
        if (previous && previous.mapped().timeSteps == shapes.size() && previous.mapped().vertexCount == vertexCount) {
            const DeformingScene& deforming = previous.mapped();
            for (std::size_t step = 0; step < shapes.size(); ++step) {
                writeVertices(rtcGetGeometryBufferData(deforming.geometry, RTC_BUFFER_TYPE_VERTEX, unsigned(step)),
                              *shapes[step]->triangles(), nullptr);
                rtcUpdateGeometryBuffer(deforming.geometry, RTC_BUFFER_TYPE_VERTEX, unsigned(step));
            }
            rtcCommitGeometry(deforming.geometry);
            rtcCommitScene(deforming.scene);
            ++(shapes.size() == 1 ? deformingRefitted_ : deformingBuilt_);
            return kept.insert(std::move(previous)).position->second.scene;
        }
        if (previous) rtcReleaseScene(previous.mapped().scene);
        DeformingScene deforming;
        deforming.scene = rtcNewScene(device_);
        // A two-level structure, the only kind in which Embree honours a geometry's own quality,
        // and dynamic: a static scene drops its per-geometry builders (the refitter among them)
        // after each commit, so that the next commit builds from scratch; on one thread 0.64 s
        // instead of 0.05 s for a million triangles.
        rtcSetSceneBuildQuality(deforming.scene, RTC_BUILD_QUALITY_LOW);
        rtcSetSceneFlags(deforming.scene, RTC_SCENE_FLAG_DYNAMIC);
        deforming.geometry = newTriangles(shapes, {}, RTC_BUILD_QUALITY_REFIT);
        attach(deforming.scene, deforming.geometry);
        deforming.timeSteps = shapes.size();
        deforming.vertexCount = vertexCount;
        rtcCommitScene(deforming.scene);
        ++deformingBuilt_;
        return kept.emplace(topology, deforming).first->second.scene;
    }

    unsigned attachInstance(RTCScene local, TransformSteps worldFromLocal) {
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(geometry, local);
        rtcSetGeometryTimeStepCount(geometry, unsigned(worldFromLocal.size()));
        for (std::size_t step = 0; step < worldFromLocal.size(); ++step)
            rtcSetGeometryTransform(geometry, unsigned(step), RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &worldFromLocal[step][0][0]);
        rtcCommitGeometry(geometry);
        return attach(top_, geometry);
    }

    void releaseScenes() {
        if (top_) rtcReleaseScene(top_);
        top_ = nullptr;
    }

    std::string deviceError_;
    RTCDevice device_ = nullptr;
    int packetWidth_ = 1;  // rays per rtcIntersect/rtcOccluded call of the batch methods
    RTCScene top_ = nullptr;
    std::unordered_map<const Shape*, ShapeScene> shapeScenes_;
    std::unordered_map<std::uint64_t, DeformingScene> deformingScenes_;  // by Shape::topologyId()
    std::vector<std::uint32_t> instanceOfGeometry_;
    std::atomic<std::int64_t> memoryBytes_{0};
    std::size_t triangleCount_ = 0;
    std::size_t deformingRefitted_ = 0;
    std::size_t deformingBuilt_ = 0;
    double buildSeconds_ = 0.0;
};

}  // namespace

void registerEmbreeAccelerator(Registrar& registrar) {
    registrar.add<Accelerator>("embree", "Embree 3 BVH (high build quality), with instancing",
                               [](const Properties&, HostServices&) { return std::make_shared<EmbreeAccelerator>(); });
}

}  // namespace engine

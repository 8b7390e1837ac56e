// The Embree 3 accelerator: the only file of the engine that includes Embree.
//
// Triangle shapes used by a single instance are copied into the top-level scene in world
// space (a flat BVH is the fastest Embree can trace); shapes shared by several instances get
// a scene of their own, instanced with RTC_GEOMETRY_TYPE_INSTANCE. Procedural shapes always go
// through an instance, so that their intersect callbacks see rays in the shape's local space.
// Static scenes use RTC_BUILD_QUALITY_HIGH (an SAH BVH with spatial splits for triangles).

#include "builtins.h"

#include <engine/accelerator.h>
#include <engine/scene.h>

#include <embree3/rtcore.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <unordered_map>
#include <utility>

namespace engine {
namespace {

// Embree passes this through rtcIntersect1 to the user-geometry callbacks, which store the
// full ShapeHit of an accepted procedural hit here.
struct EngineIntersectContext {
    RTCIntersectContext embree;
    ShapeHit* shapeHit;
};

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

void proceduralIntersect(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const Shape* shape = static_cast<const Shape*>(args->geometryUserPtr);
    RTCRayHit* rayHit = reinterpret_cast<RTCRayHit*>(args->rayhit);
    RTCRay& r = rayHit->ray;
    const Ray ray{{r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, r.tnear, r.tfar, r.time};
    ShapeHit hit;
    if (!shape->intersect(ray, args->primID, hit) || !(hit.t > r.tnear && hit.t < r.tfar)) return;
    r.tfar = hit.t;
    RTCHit& h = rayHit->hit;
    h.Ng_x = hit.geometricNormal.x;
    h.Ng_y = hit.geometricNormal.y;
    h.Ng_z = hit.geometricNormal.z;
    h.u = hit.uv.x;
    h.v = hit.uv.y;
    h.primID = args->primID;
    h.geomID = args->geomID;
    for (unsigned level = 0; level < RTC_MAX_INSTANCE_LEVEL_COUNT; ++level) h.instID[level] = args->context->instID[level];
    *reinterpret_cast<EngineIntersectContext*>(args->context)->shapeHit = hit;
}

void proceduralOccluded(const RTCOccludedFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const Shape* shape = static_cast<const Shape*>(args->geometryUserPtr);
    RTCRay* r = reinterpret_cast<RTCRay*>(args->ray);
    const Ray ray{{r->org_x, r->org_y, r->org_z}, {r->dir_x, r->dir_y, r->dir_z}, r->tnear, r->tfar, r->time};
    if (shape->occluded(ray, args->primID)) r->tfar = -kInfinity;
}

class EmbreeAccelerator final : public Accelerator {
public:
    EmbreeAccelerator() {
        device_ = rtcNewDevice("threads=0");  // Embree's builder shares TBB's pool with the renderer
        if (!device_) throw Error("cannot create the Embree device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
        rtcSetDeviceErrorFunction(device_, recordDeviceError, &deviceError_);
        rtcSetDeviceMemoryMonitorFunction(device_, reportMemory, &memoryBytes_);
    }
    ~EmbreeAccelerator() override {
        releaseScenes();
        for (auto& [shape, cached] : shapeScenes_) rtcReleaseScene(cached);
        rtcReleaseDevice(device_);
    }

    void build(const EvaluatedScene& scene) override {
        const auto start = std::chrono::steady_clock::now();
        releaseScenes();
        top_ = rtcNewScene(device_);
        rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_HIGH);

        std::unordered_map<const Shape*, int> uses;
        for (const Instance& instance : scene.instances) ++uses[instance.shape.get()];

        instanceOfGeometry_.clear();
        triangleCount_ = 0;
        std::unordered_map<const Shape*, RTCScene> keptScenes;
        for (std::uint32_t index = 0; index < scene.instances.size(); ++index) {
            const Instance& instance = scene.instances[index];
            const Shape* shape = instance.shape.get();
            const TriangleMesh* mesh = shape->triangles();
            if (mesh) triangleCount_ += mesh->triangleCount();
            unsigned geomID;
            if (mesh && uses[shape] == 1) {
                geomID = attachWorldTriangles(*mesh, instance.worldFromLocal);
            } else {
                RTCScene local = sceneForShape(*shape);
                keptScenes[shape] = local;
                geomID = attachInstance(local, instance.worldFromLocal);
            }
            if (instanceOfGeometry_.size() <= geomID) instanceOfGeometry_.resize(geomID + 1);
            instanceOfGeometry_[geomID] = index;
        }
        // Scenes of shapes no longer in use are released; the others carry over to the next frame.
        for (auto& [shape, cached] : shapeScenes_)
            if (!keptScenes.count(shape)) rtcReleaseScene(cached);
        shapeScenes_ = std::move(keptScenes);

        rtcCommitScene(top_);
        if (!deviceError_.empty()) throw Error(std::exchange(deviceError_, {}));
        buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    bool intersect(const Ray& ray, Hit& hit) const override {
        EngineIntersectContext context;
        rtcInitIntersectContext(&context.embree);
        context.shapeHit = &hit.shapeHit;
        RTCRayHit rayHit;
        setRay(ray, rayHit.ray);
        rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rayHit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(top_, &context.embree, &rayHit);
        if (rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        const unsigned topID = rayHit.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rayHit.hit.instID[0] : rayHit.hit.geomID;
        hit.t = rayHit.ray.tfar;
        hit.instance = instanceOfGeometry_[topID];
        hit.primitive = rayHit.hit.primID;
        hit.barycentric = {rayHit.hit.u, rayHit.hit.v};
        hit.geometricNormal = {rayHit.hit.Ng_x, rayHit.hit.Ng_y, rayHit.hit.Ng_z};
        return true;
    }

    bool occluded(const Ray& ray) const override {
        EngineIntersectContext context;
        rtcInitIntersectContext(&context.embree);
        ShapeHit unused;
        context.shapeHit = &unused;
        RTCRay r;
        setRay(ray, r);
        rtcOccluded1(top_, &context.embree, &r);
        return r.tfar < 0.0f;
    }

    AcceleratorStats stats() const override {
        AcceleratorStats s;
        s.buildSeconds = buildSeconds_;
        s.memoryBytes = std::size_t(std::max<std::int64_t>(0, memoryBytes_.load()));
        s.triangleCount = triangleCount_;
        s.description = "embree " + std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
                        std::to_string(RTC_VERSION_PATCH) + ", high-quality BVH";
        return s;
    }

private:
    static void setRay(const Ray& ray, RTCRay& r) {
        r.org_x = ray.origin.x;
        r.org_y = ray.origin.y;
        r.org_z = ray.origin.z;
        r.dir_x = ray.direction.x;
        r.dir_y = ray.direction.y;
        r.dir_z = ray.direction.z;
        r.tnear = ray.tMin;
        r.tfar = ray.tMax;
        r.time = ray.time;
        r.mask = 0xFFFFFFFFu;
        r.id = 0;
        r.flags = 0;
    }

    unsigned attachTriangles(RTCScene target, const TriangleMesh& mesh, const glm::mat4* worldFromLocal) {
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                     3 * sizeof(float), mesh.positions.size()));
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::vec3 p = worldFromLocal ? glm::vec3(*worldFromLocal * glm::vec4(mesh.positions[i], 1.0f)) : mesh.positions[i];
            std::memcpy(vertices + 3 * i, &p, sizeof(p));
        }
        auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                            3 * sizeof(std::uint32_t), mesh.triangleCount()));
        std::memcpy(indices, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
        rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
        rtcCommitGeometry(geometry);
        const unsigned id = rtcAttachGeometry(target, geometry);
        rtcReleaseGeometry(geometry);
        return id;
    }

    unsigned attachWorldTriangles(const TriangleMesh& mesh, const glm::mat4& worldFromLocal) {
        return attachTriangles(top_, mesh, &worldFromLocal);
    }

    RTCScene sceneForShape(const Shape& shape) {
        if (auto it = shapeScenes_.find(&shape); it != shapeScenes_.end()) return it->second;
        RTCScene local = rtcNewScene(device_);
        rtcSetSceneBuildQuality(local, RTC_BUILD_QUALITY_HIGH);
        if (const TriangleMesh* mesh = shape.triangles()) {
            attachTriangles(local, *mesh, nullptr);
        } else {
            RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
            rtcSetGeometryUserPrimitiveCount(geometry, shape.primitiveCount());
            rtcSetGeometryUserData(geometry, const_cast<Shape*>(&shape));
            rtcSetGeometryBoundsFunction(geometry, proceduralBounds, nullptr);
            rtcSetGeometryIntersectFunction(geometry, proceduralIntersect);
            rtcSetGeometryOccludedFunction(geometry, proceduralOccluded);
            rtcCommitGeometry(geometry);
            rtcAttachGeometry(local, geometry);
            rtcReleaseGeometry(geometry);
        }
        rtcCommitScene(local);
        shapeScenes_[&shape] = local;  // owns the one reference; released when the shape goes
        return local;
    }

    unsigned attachInstance(RTCScene local, const glm::mat4& worldFromLocal) {
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(geometry, local);
        rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &worldFromLocal[0][0]);
        rtcCommitGeometry(geometry);
        const unsigned id = rtcAttachGeometry(top_, geometry);
        rtcReleaseGeometry(geometry);
        return id;
    }

    void releaseScenes() {
        if (top_) rtcReleaseScene(top_);
        top_ = nullptr;
    }

    std::string deviceError_;
    RTCDevice device_ = nullptr;
    RTCScene top_ = nullptr;
    std::unordered_map<const Shape*, RTCScene> shapeScenes_;
    std::vector<std::uint32_t> instanceOfGeometry_;
    std::atomic<std::int64_t> memoryBytes_{0};
    std::size_t triangleCount_ = 0;
    double buildSeconds_ = 0.0;
};

}  // namespace

void registerEmbreeAccelerator(Registrar& registrar) {
    registrar.add<Accelerator>("embree", "Embree 3 BVH (high build quality), with instancing",
                               [](const Properties&, HostServices&) { return std::make_shared<EmbreeAccelerator>(); });
}

}  // namespace engine

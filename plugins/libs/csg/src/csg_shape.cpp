#include <csg/csg_shape.h>
#include <csg/shader_program.h>
#include <csg/tessellate.h>

#include <algorithm>
#include <cmath>

namespace csg {

namespace {

// Scratch memory of the calling render thread: sized once per thread for the largest solid it
// has traced, then reused for every ray.
Workspace& threadWorkspace(const Solid& solid) {
    thread_local Workspace workspace;
    workspace.reserve(solid);
    return workspace;
}

// Float bounds that contain the double ones.
engine::Bounds3 outwardBounds(const Box& box) {
    engine::Bounds3 result;
    if (box.empty()) return result;
    for (int i = 0; i < 3; ++i) {
        result.lower[i] = std::nextafter(static_cast<float>(box.lower[i]), -engine::kInfinity);
        result.upper[i] = std::nextafter(static_cast<float>(box.upper[i]), engine::kInfinity);
    }
    return result;
}

}  // namespace

CsgShape::CsgShape(ParsedSolid parsed) : solid_(std::move(parsed.solid)), bounds_(outwardBounds(solid_->bounds())) {
    materials = std::move(parsed.materials);
    materialNames = std::move(parsed.materialNames);
}

bool CsgShape::intersect(const engine::Ray& ray, std::uint32_t, engine::ShapeHit& hit) const {
    SurfaceHit surface;
    if (!solid_->firstHit(glm::dvec3(ray.origin), glm::dvec3(ray.direction), ray.tMin, ray.tMax,
                          threadWorkspace(*solid_), surface))
        return false;
    // The float the caller receives must itself lie strictly inside the ray's range.
    const float t = static_cast<float>(surface.t);
    if (!(t > ray.tMin && t < ray.tMax)) return false;
    hit.t = t;
    hit.geometricNormal = glm::vec3(surface.normal);
    hit.shadingNormal = glm::vec3(surface.normal);
    hit.uv = glm::vec2(surface.uv);
    hit.materialSlot = surface.materialSlot;
    return true;
}

bool CsgShape::occluded(const engine::Ray& ray, std::uint32_t) const {
    // What intersect() would accept, without the normal and uv.
    Boundary crossing;
    if (!solid_->firstCrossing(glm::dvec3(ray.origin), glm::dvec3(ray.direction), ray.tMin, ray.tMax,
                               threadWorkspace(*solid_), crossing))
        return false;
    const float t = static_cast<float>(crossing.t);
    return t > ray.tMin && t < ray.tMax;
}

engine::TriangleMesh CsgShape::tessellate(float tolerance) const { return csg::tessellate(*solid_, tolerance); }

std::optional<engine::ShaderShape> CsgShape::shaderShape() const {
    std::vector<float> program = packForShader(*solid_);
    if (program.empty()) return std::nullopt;
    engine::ShaderShape shader{csgShaderSource(), {}};
    shader.data = std::move(program);
    shader.materialSlots = static_cast<std::uint32_t>(std::max<std::size_t>(1, materialNames.size()));
    shader.costly = true;  // seconds a frame on llvmpipe, where its tessellation draws in a fraction of one
    return shader;
}

}  // namespace csg

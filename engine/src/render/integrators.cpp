// Integrators: "path" (unidirectional path tracing with next-event estimation, multiple
// importance sampling and Russian roulette), "whitted" (direct light from every light with
// hard or soft shadows, recursion through mirrors and glass only) and "normals" (the shading
// normal of the first hit, a debugging and benchmarking aid).

#include "builtins.h"

#include <engine/integrator.h>

#include <algorithm>
#include <span>
#include <type_traits>

namespace engine {

// ---------------------------------------------------------------------------------------------
// Surfaces behind hits

glm::vec3 RenderContext::offsetOrigin(const glm::vec3& p, const glm::vec3& ng, const glm::vec3& direction) {
    // The error of a float intersection grows with the magnitude of the coordinates.
    const float magnitude = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0f});
    const float offset = 1e-4f * magnitude;
    return p + (glm::dot(direction, ng) < 0.0f ? -offset : offset) * ng;
}

namespace {

// A triangle of a mesh in local space as a ray at `shutterTime` sees it: between the two shape
// steps around that time, its vertices and vertex normals interpolated linearly (as Embree
// interpolates the vertices it intersects).
struct TriangleAtTime {
    glm::vec3 p[3]{};
    glm::vec3 n[3]{};  // zero if the mesh has no normals

    TriangleAtTime(std::span<const std::shared_ptr<const Shape>> steps, const std::uint32_t index[3], float shutterTime) {
        const TriangleMesh& mesh = *steps[0]->triangles();
        if (steps.size() == 1) {
            for (int k = 0; k < 3; ++k) {
                p[k] = mesh.positions[index[k]];
                if (!mesh.normals.empty()) n[k] = mesh.normals[index[k]];
            }
            return;
        }
        const MotionSegment segment = motionSegment(shutterTime, steps.size());
        const TriangleMesh& before = *steps[segment.step]->triangles();
        const TriangleMesh& after = *steps[segment.step + 1]->triangles();
        const float f = segment.fraction;
        for (int k = 0; k < 3; ++k) {
            p[k] = (1.0f - f) * before.positions[index[k]] + f * after.positions[index[k]];
            if (!mesh.normals.empty()) n[k] = (1.0f - f) * before.normals[index[k]] + f * after.normals[index[k]];
        }
    }
};

}  // namespace

SurfaceInteraction RenderContext::interaction(const Ray& ray, const Hit& hit) const {
    const Instance& instance = scene->instances[hit.instance];
    const std::span<const std::shared_ptr<const Shape>> shapes = instance.shapesOverShutter();
    const Shape& shape = *shapes[0];
    const glm::mat4 worldFromLocal = instance.worldFromLocalAt(ray.time);
    const glm::mat3 linear(worldFromLocal);
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(linear));

    SurfaceInteraction si;
    si.time = ray.time;
    const ShutterSamples& shutter = scene->shutter;
    si.sceneTime = shutter.blurs() ? shutter.open + (shutter.close - shutter.open) * double(ray.time) : scene->time;
    std::uint32_t slot = 0;
    glm::vec3 dpdu(0.0f), dpdv(0.0f);
    if (const TriangleMesh* mesh = shape.triangles()) {
        const std::uint32_t index[3] = {mesh->indices[3 * hit.primitive], mesh->indices[3 * hit.primitive + 1],
                                        mesh->indices[3 * hit.primitive + 2]};
        const float b1 = hit.barycentric.x, b2 = hit.barycentric.y, b0 = 1.0f - b1 - b2;
        const TriangleAtTime triangle(shapes, index, ray.time);
        const glm::vec3 &p0 = triangle.p[0], &p1 = triangle.p[1], &p2 = triangle.p[2];
        si.position = glm::vec3(worldFromLocal * glm::vec4(b0 * p0 + b1 * p1 + b2 * p2, 1.0f));
        si.geometricNormal = glm::normalize(normalMatrix * glm::cross(p1 - p0, p2 - p0));
        si.shadingNormal = mesh->normals.empty()
                               ? si.geometricNormal
                               : glm::normalize(normalMatrix * (b0 * triangle.n[0] + b1 * triangle.n[1] + b2 * triangle.n[2]));
        glm::vec2 uv0(0.0f, 0.0f), uv1(1.0f, 0.0f), uv2(0.0f, 1.0f);
        if (!mesh->uvs.empty()) uv0 = mesh->uvs[index[0]], uv1 = mesh->uvs[index[1]], uv2 = mesh->uvs[index[2]];
        si.uv = b0 * uv0 + b1 * uv1 + b2 * uv2;
        const glm::vec2 duv02 = uv0 - uv2, duv12 = uv1 - uv2;
        const float determinant = duv02.x * duv12.y - duv02.y * duv12.x;
        if (std::abs(determinant) > 1e-12f) {
            const glm::vec3 dp02 = linear * (p0 - p2), dp12 = linear * (p1 - p2);
            dpdu = (duv12.y * dp02 - duv02.y * dp12) / determinant;
            dpdv = (duv02.x * dp12 - duv12.x * dp02) / determinant;
        }
        if (!mesh->faceMaterials.empty()) slot = mesh->faceMaterials[hit.primitive];
        // Authored vertex normals win over the winding order.
        if (glm::dot(si.geometricNormal, si.shadingNormal) < 0.0f) si.geometricNormal = -si.geometricNormal;
    } else {
        const ShapeHit& local = hit.shapeHit;
        si.position = ray.at(hit.t);
        si.geometricNormal = glm::normalize(normalMatrix * local.geometricNormal);
        si.shadingNormal = local.shadingNormal == glm::vec3(0.0f) ? si.geometricNormal
                                                                  : glm::normalize(normalMatrix * local.shadingNormal);
        if (glm::dot(si.geometricNormal, si.shadingNormal) < 0.0f) si.shadingNormal = -si.shadingNormal;
        si.uv = local.uv;
        slot = local.materialSlot;
    }
    // The texture footprint of one pixel, from the camera's ray cone (pbrt's approximation).
    const float footprint = pixelSpreadAngle * hit.t * glm::length(ray.direction);
    if (footprint > 0.0f) {
        if (glm::dot(dpdu, dpdu) > 0.0f) si.duvdx = {footprint / glm::length(dpdu), 0.0f};
        if (glm::dot(dpdv, dpdv) > 0.0f) si.duvdy = {0.0f, footprint / glm::length(dpdv)};
    }
    si.material = instance.materialBySlot[std::min<std::size_t>(slot, instance.materialBySlot.size() - 1)];
    si.objectId = instance.objectId;
    si.lightIndex = instance.lightIndex;
    return si;
}

bool RenderContext::visible(const SurfaceInteraction& from, const glm::vec3& direction, float distance) const {
    Ray shadow;
    shadow.origin = offsetOrigin(from.position, from.geometricNormal, direction);
    shadow.tMin = 0.0f;
    shadow.time = from.time;
    if (std::isinf(distance)) {
        shadow.direction = direction;
        shadow.tMax = kInfinity;
        return !accelerator->occluded(shadow);
    }
    // Aim from the offset origin at the sampled point itself (t = 1 there) and stop just short
    // of it. A ray parallel to `direction` from the offset origin would meet a curved light
    // elsewhere, up to the offset times tan(incidence) earlier, and the light would shadow
    // itself wherever it is seen obliquely.
    shadow.direction = from.position + distance * direction - shadow.origin;
    shadow.tMax = 1.0f - 1e-4f;
    return !accelerator->occluded(shadow);
}

namespace {

Ray spawnRay(const SurfaceInteraction& si, const glm::vec3& direction) {
    Ray ray;
    ray.origin = RenderContext::offsetOrigin(si.position, si.geometricNormal, direction);
    ray.direction = direction;
    ray.time = si.time;
    return ray;
}

float powerHeuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
}

bool isBlack(const glm::vec3& c) { return c.r <= 0.0f && c.g <= 0.0f && c.b <= 0.0f; }

// Radiance leaving a surface the ray hit: an area light's emission or an emissive material's.
glm::vec3 surfaceEmission(const RenderContext& context, const SurfaceInteraction& si, const glm::vec3& wo) {
    if (si.lightIndex >= 0) return context.scene->lights[std::size_t(si.lightIndex)]->emitted(si.geometricNormal, wo);
    return si.material->emitted(si, wo);
}

glm::vec3 environmentRadiance(const RenderContext& context, const glm::vec3& direction) {
    const Light* environment = context.scene->environment;
    return environment ? environment->environment(glm::normalize(direction)) : glm::vec3(0.0f);
}

class NormalsIntegrator final : public Integrator {
public:
    glm::vec3 radiance(const Ray& ray, const RenderContext& context, Rng&) const override {
        Hit hit;
        if (!context.accelerator->intersect(ray, hit)) return glm::vec3(0.0f);
        return 0.5f * (context.interaction(ray, hit).shadingNormal + 1.0f);
    }
};

// The longest path, in bounces after the camera ray: the key "max_depth" of the integrators that follow paths.
int readMaxDepth(const Properties& properties) { return properties.get<int>("max_depth", 8, Range{1, 1024}); }

class WhittedIntegrator final : public Integrator {
public:
    explicit WhittedIntegrator(const Properties& properties) : maxDepth_(readMaxDepth(properties)) {}

    glm::vec3 radiance(const Ray& cameraRay, const RenderContext& context, Rng& rng) const override {
        glm::vec3 result(0.0f), throughput(1.0f);
        Ray ray = cameraRay;
        for (int depth = 0; depth <= maxDepth_; ++depth) {
            Hit hit;
            if (!context.accelerator->intersect(ray, hit)) {
                result += throughput * environmentRadiance(context, ray.direction);
                break;
            }
            const SurfaceInteraction si = context.interaction(ray, hit);
            const glm::vec3 wo = -glm::normalize(ray.direction);
            // Only camera rays and mirror/glass paths see emitters: diffuse surfaces get their
            // light from the explicit light loop below.
            result += throughput * surfaceEmission(context, si, wo);
            if (si.lightIndex >= 0) break;
            if (si.material->isDelta()) {
                const auto bs = si.material->sample(si, wo, rng.next2D(), rng.next1D());
                if (!bs) break;
                throughput *= bs->weight;
                ray = spawnRay(si, bs->wi);
                continue;
            }
            for (const Light* light : context.scene->lights) {
                const auto ls = light->sample(si.position, rng.next2D());
                if (!ls || ls->pdf <= 0.0f || isBlack(ls->radiance)) continue;
                const glm::vec3 f = si.material->eval(si, wo, ls->wi);
                if (isBlack(f) || !context.visible(si, ls->wi, ls->distance)) continue;
                result += throughput * f * ls->radiance / ls->pdf;
            }
            break;
        }
        return result;
    }

private:
    int maxDepth_;
};

class PathIntegrator final : public Integrator {
public:
    explicit PathIntegrator(const Properties& properties) : maxDepth_(readMaxDepth(properties)) {}

    glm::vec3 radiance(const Ray& cameraRay, const RenderContext& context, Rng& rng) const override {
        const auto& lights = context.scene->lights;
        const float lightSelectPdf = lights.empty() ? 0.0f : 1.0f / float(lights.size());
        glm::vec3 result(0.0f), throughput(1.0f);
        Ray ray = cameraRay;
        bool specularBounce = true;  // camera rays count emission in full
        float bsdfPdf = 0.0f;
        glm::vec3 previousPosition(0.0f);

        for (int depth = 0;; ++depth) {
            Hit hit;
            if (!context.accelerator->intersect(ray, hit)) {
                const glm::vec3 background = environmentRadiance(context, ray.direction);
                if (isBlack(background)) break;
                float weight = 1.0f;
                if (!specularBounce) {
                    const glm::vec3 dir = glm::normalize(ray.direction);
                    weight = powerHeuristic(bsdfPdf, context.scene->environment->pdf(previousPosition, dir, {}) * lightSelectPdf);
                }
                result += throughput * background * weight;
                break;
            }
            const SurfaceInteraction si = context.interaction(ray, hit);
            const glm::vec3 wo = -glm::normalize(ray.direction);

            const glm::vec3 emitted = surfaceEmission(context, si, wo);
            if (!isBlack(emitted)) {
                float weight = 1.0f;
                if (si.lightIndex >= 0 && !specularBounce) {
                    const Light* light = lights[std::size_t(si.lightIndex)];
                    const float lightPdf = light->pdf(previousPosition, -wo, si.position) * lightSelectPdf;
                    weight = powerHeuristic(bsdfPdf, lightPdf);
                }
                result += throughput * emitted * weight;
            }
            if (si.lightIndex >= 0 || depth == maxDepth_) break;

            if (!si.material->isDelta() && !lights.empty()) {
                result += throughput * sampleOneLight(context, si, wo, lightSelectPdf, rng);
            }

            const auto bs = si.material->sample(si, wo, rng.next2D(), rng.next1D());
            if (!bs || isBlack(bs->weight)) break;
            throughput *= bs->weight;
            specularBounce = bs->delta;
            bsdfPdf = bs->pdf;
            previousPosition = si.position;
            ray = spawnRay(si, bs->wi);

            if (depth >= 3) {
                const float survive = std::min(0.95f, std::max({throughput.r, throughput.g, throughput.b}));
                if (rng.next1D() >= survive) break;
                throughput /= survive;
            }
        }
        return result;
    }

private:
    static glm::vec3 sampleOneLight(const RenderContext& context, const SurfaceInteraction& si, const glm::vec3& wo,
                                    float lightSelectPdf, Rng& rng) {
        const auto& lights = context.scene->lights;
        const std::size_t index = std::min(lights.size() - 1, std::size_t(rng.next1D() * float(lights.size())));
        const glm::vec2 u = rng.next2D();
        const auto ls = lights[index]->sample(si.position, u);
        if (!ls || ls->pdf <= 0.0f || isBlack(ls->radiance)) return glm::vec3(0.0f);
        const glm::vec3 f = si.material->eval(si, wo, ls->wi);
        if (isBlack(f) || !context.visible(si, ls->wi, ls->distance)) return glm::vec3(0.0f);
        const float lightPdf = ls->pdf * lightSelectPdf;
        const float weight = ls->delta ? 1.0f : powerHeuristic(lightPdf, si.material->pdf(si, wo, ls->wi));
        return f * ls->radiance * weight / lightPdf;
    }

    int maxDepth_;
};

template <class T>
void addIntegrator(Registrar& registrar, const char* name, const char* description) {
    registrar.add<Integrator>(name, description, [](const Properties& properties [[maybe_unused]], HostServices&) {
        if constexpr (std::is_constructible_v<T, const Properties&>)
            return std::make_shared<T>(properties);
        else
            return std::make_shared<T>();
    });
}

}  // namespace

void registerBuiltinIntegrators(Registrar& registrar) {
    addIntegrator<PathIntegrator>(registrar, "path", "path tracing with next-event estimation and MIS {max_depth}");
    addIntegrator<WhittedIntegrator>(registrar, "whitted", "direct light and shadows, mirror and glass recursion {max_depth}");
    addIntegrator<NormalsIntegrator>(registrar, "normals", "shading normal of the first hit, as a colour");
}

}  // namespace engine

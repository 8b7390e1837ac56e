// Integrators: "path" (unidirectional path tracing with next-event estimation, multiple
// importance sampling and Russian roulette), "whitted" (direct light from every light with
// hard or soft shadows, recursion through mirrors and glass only) and "normals" (the shading
// normal of the first hit, a debugging and benchmarking aid).

#include "builtins.h"

#include <engine/integrator.h>

#include <algorithm>
#include <memory>
#include <span>
#include <vector>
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
        if (!mesh->colors.empty())
            si.color = b0 * mesh->colors[index[0]] + b1 * mesh->colors[index[1]] + b2 * mesh->colors[index[2]];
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
        si.color = local.color;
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

Ray RenderContext::shadowRay(const SurfaceInteraction& from, const glm::vec3& direction, float distance) {
    Ray shadow;
    shadow.origin = offsetOrigin(from.position, from.geometricNormal, direction);
    shadow.tMin = 0.0f;
    shadow.time = from.time;
    if (std::isinf(distance)) {
        shadow.direction = direction;
        shadow.tMax = kInfinity;
        return shadow;
    }
    // Aim from the offset origin at the sampled point itself (t = 1 there) and stop just short
    // of it. A ray parallel to `direction` from the offset origin would meet a curved light
    // elsewhere, up to the offset times tan(incidence) earlier, and the light would shadow
    // itself wherever it is seen obliquely.
    shadow.direction = from.position + distance * direction - shadow.origin;
    shadow.tMax = 1.0f - 1e-4f;
    return shadow;
}

bool RenderContext::visible(const SurfaceInteraction& from, const glm::vec3& direction, float distance) const {
    return !accelerator->occluded(shadowRay(from, direction, distance));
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

// A batch of paths traced together, one bounce at a time: every round intersects the rays of
// the paths still going as one batch, shades each hit in the paths' order (each path with its
// own generator, drawing what it draws when traced alone), then traces the round's shadow rays
// as one batch and adds their contributions in the order they were cast. Each path's sums
// therefore see the same terms in the same order as a path traced alone: the image is bit for
// bit that of one ray at a time.
class Wavefront {
public:
    explicit Wavefront(std::size_t paths) : active_(paths) {
        for (std::size_t i = 0; i < paths; ++i) active_[i] = std::uint32_t(i);
    }

    bool done() const { return active_.empty(); }

    // One round: rayOf(path) gives a path's ray, shade(path, ray, hit) shades it, may cast
    // shadow rays (castShadow) and returns whether the path goes on; then the shadow rays are
    // traced and shadowDone(path, shadow index, blocked) is called for each in casting order.
    template <class RayOf, class Shade, class ShadowDone>
    void round(const Accelerator& accelerator, RayOf&& rayOf, Shade&& shade, ShadowDone&& shadowDone) {
        rays_.resize(active_.size());
        hits_.resize(active_.size());
        for (std::size_t k = 0; k < active_.size(); ++k) rays_[k] = rayOf(active_[k]);
        accelerator.intersectBatch(rays_, hits_);
        shadowRays_.clear();
        shadowOwners_.clear();
        next_.clear();
        for (std::size_t k = 0; k < active_.size(); ++k) {
            current_ = active_[k];
            if (shade(active_[k], rays_[k], hits_[k])) next_.push_back(active_[k]);
        }
        if (!shadowRays_.empty()) {
            if (blockedSize_ < shadowRays_.size()) {
                blocked_ = std::make_unique<bool[]>(shadowRays_.size());
                blockedSize_ = shadowRays_.size();
            }
            const std::span<bool> blocked(blocked_.get(), shadowRays_.size());
            accelerator.occludedBatch(shadowRays_, blocked);
            for (std::size_t j = 0; j < shadowRays_.size(); ++j) shadowDone(shadowOwners_[j], j, blocked[j]);
        }
        active_.swap(next_);
    }

    // Called from shade(): a shadow ray of the path being shaded; returns its index.
    std::size_t castShadow(const Ray& ray) {
        shadowRays_.push_back(ray);
        shadowOwners_.push_back(current_);
        return shadowRays_.size() - 1;
    }

private:
    std::vector<std::uint32_t> active_, next_;
    std::vector<Ray> rays_;
    std::vector<Hit> hits_;
    std::vector<Ray> shadowRays_;
    std::vector<std::uint32_t> shadowOwners_;
    std::unique_ptr<bool[]> blocked_;
    std::size_t blockedSize_ = 0;
    std::uint32_t current_ = 0;
};

// An integrator that traces batches: radiance() is a batch of one, so that a ray alone and a
// ray in a batch take the same code.
class BatchIntegrator : public Integrator {
public:
    glm::vec3 radiance(const Ray& ray, const RenderContext& context, Rng& rng) const final {
        glm::vec3 out;
        radianceBatch(std::span<const Ray>(&ray, 1), context, std::span<Rng>(&rng, 1), std::span<glm::vec3>(&out, 1));
        return out;
    }
};

class NormalsIntegrator final : public BatchIntegrator {
public:
    void radianceBatch(std::span<const Ray> rays, const RenderContext& context, std::span<Rng>,
                       std::span<glm::vec3> out) const override {
        std::vector<Hit> hits(rays.size());
        context.accelerator->intersectBatch(rays, hits);
        for (std::size_t i = 0; i < rays.size(); ++i)
            out[i] = hits[i].t == kInfinity ? glm::vec3(0.0f) : 0.5f * (context.interaction(rays[i], hits[i]).shadingNormal + 1.0f);
    }
};

// The longest path, in bounces after the camera ray: the key "max_depth" of the integrators that follow paths.
int readMaxDepth(const Properties& properties) { return properties.get<int>("max_depth", 8, Range{1, 1024}); }

class WhittedIntegrator final : public BatchIntegrator {
public:
    explicit WhittedIntegrator(const Properties& properties) : maxDepth_(readMaxDepth(properties)) {}

    void radianceBatch(std::span<const Ray> cameraRays, const RenderContext& context, std::span<Rng> rngs,
                       std::span<glm::vec3> out) const override {
        struct Path {
            Ray ray;
            glm::vec3 throughput{1.0f};
        };
        std::vector<Path> paths(cameraRays.size());
        for (std::size_t i = 0; i < cameraRays.size(); ++i) paths[i].ray = cameraRays[i], out[i] = glm::vec3(0.0f);
        std::vector<glm::vec3> shadowTerms;  // what each shadow ray of a round adds if it is not blocked
        Wavefront wavefront(cameraRays.size());
        for (int depth = 0; depth <= maxDepth_ && !wavefront.done(); ++depth) {
            shadowTerms.clear();
            wavefront.round(
                *context.accelerator, [&](std::uint32_t i) { return paths[i].ray; },
                [&](std::uint32_t i, const Ray& ray, const Hit& hit) {
                    Path& path = paths[i];
                    glm::vec3& result = out[i];
                    Rng& rng = rngs[i];
                    if (hit.t == kInfinity) {
                        result += path.throughput * environmentRadiance(context, ray.direction);
                        return false;
                    }
                    const SurfaceInteraction si = context.interaction(ray, hit);
                    const glm::vec3 wo = -glm::normalize(ray.direction);
                    // Only camera rays and mirror/glass paths see emitters: diffuse surfaces get their
                    // light from the explicit light loop below.
                    result += path.throughput * surfaceEmission(context, si, wo);
                    if (si.lightIndex >= 0) return false;
                    if (si.material->isDelta()) {
                        const auto bs = si.material->sample(si, wo, rng.next2D(), rng.next1D());
                        if (!bs) return false;
                        path.throughput *= bs->weight;
                        path.ray = spawnRay(si, bs->wi);
                        return true;
                    }
                    for (const Light* light : context.scene->lights) {
                        const auto ls = light->sample(si.position, rng.next2D());
                        if (!ls || ls->pdf <= 0.0f || isBlack(ls->radiance)) continue;
                        const glm::vec3 f = si.material->eval(si, wo, ls->wi);
                        if (isBlack(f)) continue;
                        wavefront.castShadow(RenderContext::shadowRay(si, ls->wi, ls->distance));
                        shadowTerms.push_back(path.throughput * f * ls->radiance / ls->pdf);
                    }
                    return false;
                },
                [&](std::uint32_t i, std::size_t shadow, bool blocked) {
                    if (!blocked) out[i] += shadowTerms[shadow];
                });
        }
    }

private:
    int maxDepth_;
};

class PathIntegrator final : public BatchIntegrator {
public:
    explicit PathIntegrator(const Properties& properties) : maxDepth_(readMaxDepth(properties)) {}

    void radianceBatch(std::span<const Ray> cameraRays, const RenderContext& context, std::span<Rng> rngs,
                       std::span<glm::vec3> out) const override {
        const auto& lights = context.scene->lights;
        const float lightSelectPdf = lights.empty() ? 0.0f : 1.0f / float(lights.size());
        struct Path {
            Ray ray;
            glm::vec3 throughput{1.0f};
            bool specularBounce = true;  // camera rays count emission in full
            float bsdfPdf = 0.0f;
            glm::vec3 previousPosition{0.0f};
            // Next-event estimation of this round: added as lightThroughput * lightValue if
            // its shadow ray is not blocked, as lightThroughput * 0 if it is.
            glm::vec3 lightThroughput{0.0f};
            glm::vec3 lightValue{0.0f};
        };
        std::vector<Path> paths(cameraRays.size());
        for (std::size_t i = 0; i < cameraRays.size(); ++i) paths[i].ray = cameraRays[i], out[i] = glm::vec3(0.0f);
        Wavefront wavefront(cameraRays.size());
        for (int depth = 0; !wavefront.done(); ++depth) {
            wavefront.round(
                *context.accelerator, [&](std::uint32_t i) { return paths[i].ray; },
                [&](std::uint32_t i, const Ray& ray, const Hit& hit) {
                    Path& path = paths[i];
                    glm::vec3& result = out[i];
                    Rng& rng = rngs[i];
                    if (hit.t == kInfinity) {
                        const glm::vec3 background = environmentRadiance(context, ray.direction);
                        if (isBlack(background)) return false;
                        float weight = 1.0f;
                        if (!path.specularBounce) {
                            const glm::vec3 dir = glm::normalize(ray.direction);
                            weight = powerHeuristic(path.bsdfPdf,
                                                    context.scene->environment->pdf(path.previousPosition, dir, {}) * lightSelectPdf);
                        }
                        result += path.throughput * background * weight;
                        return false;
                    }
                    const SurfaceInteraction si = context.interaction(ray, hit);
                    const glm::vec3 wo = -glm::normalize(ray.direction);

                    const glm::vec3 emitted = surfaceEmission(context, si, wo);
                    if (!isBlack(emitted)) {
                        float weight = 1.0f;
                        if (si.lightIndex >= 0 && !path.specularBounce) {
                            const Light* light = lights[std::size_t(si.lightIndex)];
                            const float lightPdf = light->pdf(path.previousPosition, -wo, si.position) * lightSelectPdf;
                            weight = powerHeuristic(path.bsdfPdf, lightPdf);
                        }
                        result += path.throughput * emitted * weight;
                    }
                    if (si.lightIndex >= 0 || depth == maxDepth_) return false;

                    if (!si.material->isDelta() && !lights.empty()) {
                        path.lightThroughput = path.throughput;
                        Ray shadow;
                        if (sampleOneLight(context, si, wo, lightSelectPdf, rng, path.lightValue, shadow))
                            wavefront.castShadow(shadow);
                        else
                            result += path.throughput * glm::vec3(0.0f);
                    }

                    const auto bs = si.material->sample(si, wo, rng.next2D(), rng.next1D());
                    if (!bs || isBlack(bs->weight)) return false;
                    path.throughput *= bs->weight;
                    path.specularBounce = bs->delta;
                    path.bsdfPdf = bs->pdf;
                    path.previousPosition = si.position;
                    path.ray = spawnRay(si, bs->wi);

                    if (depth >= 3) {
                        const float survive = std::min(0.95f, std::max({path.throughput.r, path.throughput.g, path.throughput.b}));
                        if (rng.next1D() >= survive) return false;
                        path.throughput /= survive;
                    }
                    return true;
                },
                [&](std::uint32_t i, std::size_t, bool blocked) {
                    out[i] += paths[i].lightThroughput * (blocked ? glm::vec3(0.0f) : paths[i].lightValue);
                });
        }
    }

private:
    // One light chosen uniformly and sampled: false if it contributes nothing whatever the
    // shadow ray finds, else its contribution if `shadow` is not blocked.
    static bool sampleOneLight(const RenderContext& context, const SurfaceInteraction& si, const glm::vec3& wo,
                               float lightSelectPdf, Rng& rng, glm::vec3& value, Ray& shadow) {
        const auto& lights = context.scene->lights;
        const std::size_t index = std::min(lights.size() - 1, std::size_t(rng.next1D() * float(lights.size())));
        const glm::vec2 u = rng.next2D();
        const auto ls = lights[index]->sample(si.position, u);
        if (!ls || ls->pdf <= 0.0f || isBlack(ls->radiance)) return false;
        const glm::vec3 f = si.material->eval(si, wo, ls->wi);
        if (isBlack(f)) return false;
        const float lightPdf = ls->pdf * lightSelectPdf;
        const float weight = ls->delta ? 1.0f : powerHeuristic(lightPdf, si.material->pdf(si, wo, ls->wi));
        value = f * ls->radiance * weight / lightPdf;
        shadow = RenderContext::shadowRay(si, ls->wi, ls->distance);
        return true;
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

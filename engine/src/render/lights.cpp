// Built-in lights: "point", "directional", "quad" and "sphere" (lights), "constant" and
// "image" (environments).
//
// The path integrator weights light samples against BSDF samples that hit the same light
// (multiple importance sampling), so each light's pdf() is exactly the solid-angle density
// its sample() draws from.

#include "builtins.h"
#include "render/image_map.h"
#include "render/sampling.h"

#include <engine/light.h>
#include <engine/raster.h>
#include <engine/ray_sphere.h>

#include <cmath>

namespace engine {
namespace {

glm::vec3 requiredDirection(const Properties& p, std::string_view key, glm::vec3 value) {
    if (!(glm::dot(value, value) > 0.0f)) throw p.error(key, "must not be the zero vector");
    return glm::normalize(value);
}

// ---------------------------------------------------------------------------------------------
// Delta lights

class PointLight final : public Light {
public:
    PointLight(glm::vec3 position, glm::vec3 intensity) : position_(position), intensity_(intensity) {}

    std::optional<LightSample> sample(const glm::vec3& point, glm::vec2) const override {
        const glm::vec3 d = position_ - point;
        const float distance2 = glm::dot(d, d);
        if (!(distance2 > 0.0f)) return std::nullopt;
        const float distance = std::sqrt(distance2);
        return LightSample{d / distance, distance, intensity_ / distance2, 1.0f, true};
    }
    float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }
    bool isDelta() const override { return true; }
    std::optional<LightPreview> preview() const override {
        return LightPreview{LightPreview::Kind::Point, position_, glm::vec3(0.0f), false, intensity_};
    }

private:
    glm::vec3 position_;
    glm::vec3 intensity_;  // W/sr
};

class DirectionalLight final : public Light {
public:
    DirectionalLight(glm::vec3 direction, glm::vec3 irradiance) : towardsLight_(-direction), irradiance_(irradiance) {}

    std::optional<LightSample> sample(const glm::vec3&, glm::vec2) const override {
        return LightSample{towardsLight_, kInfinity, irradiance_, 1.0f, true};
    }
    float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }
    bool isDelta() const override { return true; }
    std::optional<LightPreview> preview() const override {
        return LightPreview{LightPreview::Kind::Directional, glm::vec3(0.0f), -towardsLight_, false, irradiance_};
    }

private:
    glm::vec3 towardsLight_;  // unit
    glm::vec3 irradiance_;    // W/m^2 on a surface facing the light
};

// ---------------------------------------------------------------------------------------------
// Quad

// A parallelogram centre +- u/2 +- v/2 emitting uniform radiance on the side of cross(u, v)
// (or both sides), sampled uniformly by area.
class QuadLight final : public Light {
public:
    QuadLight(glm::vec3 center, glm::vec3 u, glm::vec3 v, glm::vec3 radiance, bool twoSided)
        : center_(center), u_(u), v_(v), radiance_(radiance), twoSided_(twoSided) {
        const glm::vec3 n = glm::cross(u, v);
        area_ = glm::length(n);
        normal_ = n / area_;
        TriangleMesh mesh;
        mesh.positions = {center - 0.5f * u - 0.5f * v, center + 0.5f * u - 0.5f * v, center + 0.5f * u + 0.5f * v,
                          center - 0.5f * u + 0.5f * v};
        mesh.uvs = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
        mesh.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise around cross(u, v)
        shape_ = std::make_shared<MeshShape>(std::move(mesh));
    }

    std::optional<LightSample> sample(const glm::vec3& point, glm::vec2 u) const override {
        const glm::vec3 lightPoint = center_ + (u.x - 0.5f) * u_ + (u.y - 0.5f) * v_;
        const glm::vec3 d = lightPoint - point;
        const float distance = glm::length(d);
        if (!(distance > 0.0f)) return std::nullopt;
        const glm::vec3 wi = d / distance;
        const float density = pdf(point, wi, lightPoint);
        if (!(density > 0.0f)) return std::nullopt;
        return LightSample{wi, distance, radiance_, density, false};
    }

    float pdf(const glm::vec3& point, const glm::vec3& wi, const glm::vec3& lightPoint) const override {
        const float cosLight = -glm::dot(wi, normal_);
        if (!twoSided_ && cosLight <= 0.0f) return 0.0f;
        const glm::vec3 d = lightPoint - point;
        // Area density 1 / area converted to solid angle: distance^2 / (|cos| area).
        const float denominator = std::abs(cosLight) * area_;
        return denominator > 0.0f ? glm::dot(d, d) / denominator : 0.0f;
    }

    glm::vec3 emitted(const glm::vec3&, const glm::vec3& wo) const override {
        // The plane's own normal decides the side, whatever winding the hit reports.
        return twoSided_ || glm::dot(normal_, wo) > 0.0f ? radiance_ : glm::vec3(0.0f);
    }

    std::shared_ptr<const Shape> shape() const override { return shape_; }
    // Seen from afar the quad is a point sending L A |cos| along each direction.
    std::optional<LightPreview> preview() const override {
        return LightPreview{LightPreview::Kind::Point, center_, normal_, twoSided_, radiance_ * area_};
    }

private:
    glm::vec3 center_, u_, v_;
    glm::vec3 normal_{0.0f};
    float area_ = 0.0f;
    glm::vec3 radiance_;
    bool twoSided_;
    std::shared_ptr<const Shape> shape_;
};

// ---------------------------------------------------------------------------------------------
// Sphere

// The exact sphere as a procedural shape (one primitive), so that the rays that hit it are
// exactly the directions the light samples from its cone.
class SphereShape final : public Shape, public RasterShape {
public:
    SphereShape(glm::vec3 center, float radius) : center_(center), radius_(radius) {}

    Bounds3 bounds() const override { return {center_ - glm::vec3(radius_), center_ + glm::vec3(radius_)}; }
    std::uint32_t primitiveCount() const override { return 1; }
    Bounds3 primitiveBounds(std::uint32_t) const override { return bounds(); }

    bool intersect(const Ray& ray, std::uint32_t, ShapeHit& hit) const override {
        float t;
        if (!nearestHit(ray, t)) return false;
        const glm::vec3 n = glm::normalize(ray.at(t) - center_);
        hit.t = t;
        hit.geometricNormal = n;
        hit.shadingNormal = n;
        float phi = std::atan2(-n.z, n.x);
        if (phi < 0.0f) phi += 2.0f * kPi;
        hit.uv = {phi / (2.0f * kPi), 1.0f - std::acos(std::clamp(n.y, -1.0f, 1.0f)) * kInvPi};
        hit.materialSlot = 0;
        return true;
    }

    bool occluded(const Ray& ray, std::uint32_t) const override {
        float t;
        return nearestHit(ray, t);
    }

    // A latitude-longitude sphere whose vertices lie on the surface and whose faces stay
    // within `tolerance` of it.
    TriangleMesh tessellate(float tolerance) const override {
        // A chord spanning angle 2 pi / n is off the arc by r (1 - cos(pi / n)).
        const float ratio = std::clamp(1.0f - tolerance / radius_, -1.0f, 1.0f);
        const float angle = std::acos(ratio);
        const int longitude = std::clamp(angle > 0.0f ? int(std::ceil(kPi / angle)) : 1024, 8, 1024);
        const int latitude = std::max(4, longitude / 2);
        TriangleMesh mesh;
        for (int i = 0; i <= latitude; ++i) {
            const float theta = kPi * float(i) / float(latitude);
            for (int j = 0; j <= longitude; ++j) {
                const float phi = 2.0f * kPi * float(j) / float(longitude);
                const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
                mesh.positions.push_back(center_ + radius_ * n);
                mesh.normals.push_back(n);
                mesh.uvs.emplace_back(float(j) / float(longitude), 1.0f - float(i) / float(latitude));
            }
        }
        const auto index = [&](int i, int j) { return std::uint32_t(i * (longitude + 1) + j); };
        for (int i = 0; i < latitude; ++i) {
            for (int j = 0; j < longitude; ++j) {
                // Counter-clockwise seen from outside; the degenerate triangles at the poles are skipped.
                if (i > 0) mesh.indices.insert(mesh.indices.end(), {index(i, j), index(i + 1, j), index(i, j + 1)});
                if (i + 1 < latitude)
                    mesh.indices.insert(mesh.indices.end(), {index(i, j + 1), index(i + 1, j), index(i + 1, j + 1)});
            }
        }
        return mesh;
    }

private:
    bool nearestHit(const Ray& ray, float& t) const {
        double root;
        return nearestSphereHit(ray, center_, radius_, root, t);
    }

    glm::vec3 center_;
    float radius_;
};

// A sphere emitting uniform radiance outwards. Points outside sample the cone of directions
// that see the sphere; points inside see its unlit inner side and get no light.
class SphereLight final : public Light {
public:
    SphereLight(glm::vec3 center, float radius, glm::vec3 radiance)
        : center_(center), radius_(radius), radiance_(radiance), shape_(std::make_shared<SphereShape>(center, radius)) {}

    std::optional<LightSample> sample(const glm::vec3& point, glm::vec2 u) const override {
        Cone cone;
        if (!visibleCone(point, cone)) return std::nullopt;
        const glm::vec3 local = sampling::uniformCone(u, cone.cosThetaMax, cone.oneMinusCosThetaMax);
        const glm::vec3 wi = glm::normalize(Frame::fromNormal(cone.axis).toWorld(local));
        // Distance to the near side along wi: d cos - sqrt(r^2 - d^2 sin^2).
        const float sin2 = local.x * local.x + local.y * local.y;
        const float distance =
            cone.distance * local.z - std::sqrt(std::max(0.0f, radius_ * radius_ - cone.distance * cone.distance * sin2));
        return LightSample{wi, std::max(distance, 0.0f), radiance_, sampling::uniformConePdf(cone.oneMinusCosThetaMax),
                           false};
    }

    float pdf(const glm::vec3& point, const glm::vec3& wi, const glm::vec3&) const override {
        Cone cone;
        if (!visibleCone(point, cone) || glm::dot(wi, cone.axis) <= 0.0f) return 0.0f;
        // Inside the cone when sin^2 of the angle to the axis is at most sin^2(theta_max);
        // comparing sines keeps the test exact for cones too narrow for their cosine. The
        // small relative margin keeps sampled and hit directions at the rim inside.
        const glm::vec3 c = glm::cross(wi, cone.axis);
        if (glm::dot(c, c) > cone.sin2ThetaMax * (1.0f + 1e-4f)) return 0.0f;
        return sampling::uniformConePdf(cone.oneMinusCosThetaMax);
    }

    glm::vec3 emitted(const glm::vec3& lightNormal, const glm::vec3& wo) const override {
        return glm::dot(lightNormal, wo) > 0.0f ? radiance_ : glm::vec3(0.0f);
    }

    std::shared_ptr<const Shape> shape() const override { return shape_; }
    // Seen from afar the sphere is a point sending L pi r^2 in every direction.
    std::optional<LightPreview> preview() const override {
        return LightPreview{LightPreview::Kind::Point, center_, glm::vec3(0.0f), false, radiance_ * (kPi * radius_ * radius_)};
    }

private:
    struct Cone {
        glm::vec3 axis;  // unit, towards the centre
        float distance;  // to the centre
        float sin2ThetaMax, cosThetaMax, oneMinusCosThetaMax;
    };

    bool visibleCone(const glm::vec3& point, Cone& cone) const {
        const glm::vec3 toCenter = center_ - point;
        const float distance2 = glm::dot(toCenter, toCenter);
        if (!(distance2 > radius_ * radius_)) return false;
        cone.distance = std::sqrt(distance2);
        cone.axis = toCenter / cone.distance;
        cone.sin2ThetaMax = radius_ * radius_ / distance2;
        cone.cosThetaMax = std::sqrt(std::max(0.0f, 1.0f - cone.sin2ThetaMax));
        cone.oneMinusCosThetaMax = cone.sin2ThetaMax / (1.0f + cone.cosThetaMax);
        return true;
    }

    glm::vec3 center_;
    float radius_;
    glm::vec3 radiance_;
    std::shared_ptr<const Shape> shape_;
};

// ---------------------------------------------------------------------------------------------
// Environments

class ConstantEnvironment final : public Environment {
public:
    explicit ConstantEnvironment(glm::vec3 radiance) : radiance_(radiance) {}

    std::optional<LightSample> sample(const glm::vec3&, glm::vec2 u) const override {
        return LightSample{sampling::uniformSphere(u), kInfinity, radiance_, sampling::kUniformSpherePdf, false};
    }
    float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return sampling::kUniformSpherePdf; }
    glm::vec3 environment(const glm::vec3&) const override { return radiance_; }

private:
    glm::vec3 radiance_;
};

// A latitude-longitude (equirectangular) image around the scene: the top row is +y, the image
// centre looks along -z and +x is a quarter turn to the right of it. Directions are drawn
// from a piecewise-constant density over the image.
class ImageEnvironment final : public Environment {
public:
    ImageEnvironment(ImageMap image, float scale, float rotateDegrees)
        : image_(std::move(image)), scale_(scale),
          worldFromEnvironment_(glm::mat3_cast(glm::angleAxis(radians(rotateDegrees), glm::vec3(0.0f, 1.0f, 0.0f)))),
          distribution_(samplingWeights(image_), image_.width(), image_.height()) {}

    std::optional<LightSample> sample(const glm::vec3& point, glm::vec2 u) const override {
        float imagePdf = 0.0f;
        const glm::vec2 st = distribution_.sample(u, imagePdf);
        if (!(imagePdf > 0.0f)) return std::nullopt;
        const glm::vec3 wi = glm::normalize(worldFromEnvironment_ * direction(st));
        // The density as pdf() computes it for wi, so both MIS strategies see the same value
        // (the two differ only on cell borders, where rounding may pick the neighbour cell).
        const float density = pdf(point, wi, {});
        if (!(density > 0.0f)) return std::nullopt;
        return LightSample{wi, kInfinity, environment(wi), density, false};
    }

    float pdf(const glm::vec3&, const glm::vec3& wi, const glm::vec3&) const override {
        const glm::vec3 local = glm::transpose(worldFromEnvironment_) * wi;
        // From the horizontal components: 1 - y^2 rounds to 0 near the poles.
        const float sinTheta = std::sqrt(local.x * local.x + local.z * local.z);
        if (!(sinTheta > 0.0f)) return 0.0f;
        // d omega = sin(theta) d theta d phi = 2 pi^2 sin(theta) ds dt.
        return distribution_.pdf(imageCoordinates(local)) / (2.0f * kPi * kPi * sinTheta);
    }

    glm::vec3 environment(const glm::vec3& dir) const override {
        const glm::vec2 st = imageCoordinates(glm::transpose(worldFromEnvironment_) * dir);
        return scale_ * image_.bilinear(st, ImageMap::Wrap::Repeat, ImageMap::Wrap::Clamp);
    }

private:
    // s = phi / (2 pi) across, t = theta / pi down from +y.
    static glm::vec2 imageCoordinates(const glm::vec3& d) {
        // atan2 rather than acos(y), which is inaccurate near the poles; both coordinates stay
        // inside [0, 1) as the distribution's cells require.
        const float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
        float phi = std::atan2(-d.x, d.z);
        if (phi < 0.0f) phi += 2.0f * kPi;
        constexpr float kBelowOne = 1.0f - 0x1p-24f;
        return {std::min(phi / (2.0f * kPi), kBelowOne), std::min(theta * kInvPi, kBelowOne)};
    }
    static glm::vec3 direction(glm::vec2 st) {
        const float theta = kPi * st.y, phi = 2.0f * kPi * st.x;
        const float sinTheta = std::sin(theta);
        return {-sinTheta * std::sin(phi), std::cos(theta), sinTheta * std::cos(phi)};
    }

    // Per pixel cell: the mean luminance of the bilinearly interpolated image over the cell,
    // times sin(theta). In each axis a cell sees its own texel with weight 3/4 and each
    // neighbour with 1/8, so the density is close to proportional to what the lookups return
    // and positive wherever they are.
    static std::vector<float> samplingWeights(const ImageMap& image) {
        static constexpr float kKernel[3] = {0.125f, 0.75f, 0.125f};
        const int w = image.width(), h = image.height();
        std::vector<float> weights(std::size_t(w) * std::size_t(h));
        for (int y = 0; y < h; ++y) {
            const float sinTheta = std::sin(kPi * (float(y) + 0.5f) / float(h));
            for (int x = 0; x < w; ++x) {
                float mean = 0.0f;
                for (int dy = -1; dy <= 1; ++dy) {
                    const int yy = std::clamp(y + dy, 0, h - 1);  // as the lookups clamp vertically
                    for (int dx = -1; dx <= 1; ++dx)
                        mean += kKernel[dx + 1] * kKernel[dy + 1] * luminance(image.texel((x + dx + w) % w, yy));
                }
                weights[std::size_t(y) * std::size_t(w) + std::size_t(x)] = mean * sinTheta;
            }
        }
        return weights;
    }

    ImageMap image_;
    float scale_;
    glm::mat3 worldFromEnvironment_;
    sampling::Distribution2D distribution_;
};

}  // namespace

void registerBuiltinLights(Registrar& registrar) {
    registrar.add<Light>("point", "isotropic point light", [](const Properties& p, HostServices&) {
        return std::make_shared<PointLight>(p.getRequired<glm::vec3>("position"),
                                            p.getColor("intensity", glm::vec3(1.0f)));
    });
    registrar.add<Light>("directional", "parallel light from infinitely far away", [](const Properties& p,
                                                                                      HostServices&) {
        const glm::vec3 direction = requiredDirection(p, "direction", p.get<glm::vec3>("direction", {0.0f, -1.0f, 0.0f}));
        return std::make_shared<DirectionalLight>(direction, p.getColor("irradiance", glm::vec3(1.0f)));
    });
    registrar.add<Light>("quad", "parallelogram area light", [](const Properties& p, HostServices&) {
        const glm::vec3 center = p.getRequired<glm::vec3>("center");
        const glm::vec3 u = p.getRequired<glm::vec3>("u");
        const glm::vec3 v = p.getRequired<glm::vec3>("v");
        const glm::vec3 n = glm::cross(u, v);
        if (!(glm::dot(n, n) > 0.0f)) throw p.error("v", "edges u and v must not be zero or parallel");
        return std::make_shared<QuadLight>(center, u, v, p.getColor("radiance", glm::vec3(1.0f)),
                                           p.get<bool>("two_sided", false));
    });
    registrar.add<Light>("sphere", "spherical area light", [](const Properties& p, HostServices&) {
        return std::make_shared<SphereLight>(p.getRequired<glm::vec3>("center"),
                                             p.getRequired<float>("radius", Range::positive()),
                                             p.getColor("radiance", glm::vec3(1.0f)));
    });

    registrar.add<Environment>("constant", "uniform radiance from every direction", [](const Properties& p,
                                                                                       HostServices&) {
        return std::make_shared<ConstantEnvironment>(p.getColor("radiance", glm::vec3(1.0f)));
    });
    registrar.add<Environment>("image", "latitude-longitude environment image, importance sampled",
                               [](const Properties& p, HostServices&) {
                                   const std::filesystem::path file = p.getPath("file");
                                   const float scale = p.get<float>("scale", 1.0f, Range::nonNegative());
                                   const float rotate = p.get<float>("rotate", 0.0f);
                                   try {
                                       return std::make_shared<ImageEnvironment>(ImageMap::load(file), scale, rotate);
                                   } catch (const SceneError&) {
                                       throw;
                                   } catch (const Error& e) {
                                       throw p.error("file", e.what());
                                   }
                               });
}

}  // namespace engine

// Built-in materials: "diffuse", "glossy", "mirror", "dielectric" and "emissive".
//
// Every material evaluates in the local shading frame (z = shading normal). The integrators
// combine light sampling and BSDF sampling with multiple importance sampling, so for each
// material pdf() is exactly the density sample() draws from, and sample()'s weight is
// eval() / pdf() for the direction it returns.

#include "builtins.h"
#include "render/sampling.h"

#include <engine/material.h>

namespace engine {

MaterialPreview Material::preview() const {
    MaterialPreview preview;
    preview.color = std::make_shared<ConstantTexture>(albedo(SurfaceInteraction{}));
    return preview;
}

namespace {

// The shading frame at a hit as seen from wo. Opaque materials are two-sided: the side of the
// geometric normal that wo lies on is the front, so back faces of open meshes shade too.
struct LocalFrame {
    Frame frame;
    glm::vec3 wo{0.0f};       // local
    glm::vec3 frontNormal{0.0f};  // geometric normal, turned towards wo
    // False when wo is below the shading normal although above the geometric one (bent
    // interpolated normals): such points reflect nothing rather than produce NaNs.
    bool valid = false;

    LocalFrame(const SurfaceInteraction& si, const glm::vec3& woWorld) {
        const float side = glm::dot(woWorld, si.geometricNormal) < 0.0f ? -1.0f : 1.0f;
        frontNormal = side * si.geometricNormal;
        frame = Frame::fromNormal(side * si.shadingNormal);
        wo = frame.toLocal(woWorld);
        valid = wo.z > 0.0f;
    }

    // wi in the local frame if it leaves on wo's side of both normals, so that no light leaks
    // through the surface where shading normals bend away from the geometric one.
    bool reflected(const glm::vec3& wiWorld, glm::vec3& wiLocal) const {
        wiLocal = frame.toLocal(wiWorld);
        return valid && wiLocal.z > 0.0f && glm::dot(wiWorld, frontNormal) > 0.0f;
    }
};

class DiffuseMaterial final : public Material {
public:
    explicit DiffuseMaterial(std::shared_ptr<Texture> albedo) : albedo_(std::move(albedo)) {}

    glm::vec3 eval(const SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const override {
        const LocalFrame local(si, wo);
        glm::vec3 wiLocal;
        if (!local.reflected(wi, wiLocal)) return glm::vec3(0.0f);
        return si.color * albedo_->eval(si.textureCoord()) * (kInvPi * wiLocal.z);
    }

    float pdf(const SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const override {
        const LocalFrame local(si, wo);
        glm::vec3 wiLocal;
        if (!local.reflected(wi, wiLocal)) return 0.0f;
        return sampling::cosineHemispherePdf(wiLocal.z);
    }

    std::optional<BsdfSample> sample(const SurfaceInteraction& si, const glm::vec3& wo, glm::vec2 u,
                                     float) const override {
        const LocalFrame local(si, wo);
        if (!local.valid) return std::nullopt;
        const glm::vec3 wiLocal = sampling::cosineHemisphere(u);
        const glm::vec3 wi = local.frame.toWorld(wiLocal);
        if (wiLocal.z <= 0.0f || glm::dot(wi, local.frontNormal) <= 0.0f) return std::nullopt;
        // f cos / pdf = (albedo / pi) cos / (cos / pi).
        return BsdfSample{wi, si.color * albedo_->eval(si.textureCoord()), sampling::cosineHemispherePdf(wiLocal.z), false};
    }

    glm::vec3 albedo(const SurfaceInteraction& si) const override { return si.color * albedo_->eval(si.textureCoord()); }
    MaterialPreview preview() const override { return {MaterialPreview::Model::Diffuse, albedo_}; }

private:
    std::shared_ptr<Texture> albedo_;
};

// A GGX specular layer with Schlick Fresnel over a Lambertian base. The base is weighted by
// (1 - F(cos theta_o)) (1 - F(cos theta_i)): symmetric in wo and wi (reciprocal), and never
// more than the light the specular layer lets through, so a white base with f0 = 1 reflects
// only the (energy-losing) specular lobe and the sum stays <= 1.
class GlossyMaterial final : public Material {
public:
    GlossyMaterial(std::shared_ptr<Texture> albedo, std::shared_ptr<Texture> specular, float roughness)
        : albedo_(std::move(albedo)), specular_(std::move(specular)), roughness_(roughness),
          alpha_(std::max(roughness * roughness, 1e-3f)) {}

    glm::vec3 eval(const SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const override {
        const LocalFrame local(si, wo);
        glm::vec3 wiLocal;
        if (!local.reflected(wi, wiLocal)) return glm::vec3(0.0f);
        const Lobes lobes = lookup(si);
        return evalLocal(lobes, local.wo, wiLocal);
    }

    float pdf(const SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const override {
        const LocalFrame local(si, wo);
        glm::vec3 wiLocal;
        if (!local.reflected(wi, wiLocal)) return 0.0f;
        return pdfLocal(specularProbability(lookup(si), local.wo.z), local.wo, wiLocal);
    }

    std::optional<BsdfSample> sample(const SurfaceInteraction& si, const glm::vec3& wo, glm::vec2 u,
                                     float uLobe) const override {
        const LocalFrame local(si, wo);
        if (!local.valid) return std::nullopt;
        const Lobes lobes = lookup(si);
        const float pSpecular = specularProbability(lobes, local.wo.z);
        if (pSpecular < 0.0f) return std::nullopt;  // black material
        glm::vec3 wiLocal;
        if (uLobe < pSpecular) {
            const glm::vec3 wh = sampling::ggx::sampleVisibleNormal(local.wo, alpha_, u);
            wiLocal = sampling::reflect(local.wo, wh);
        } else {
            wiLocal = sampling::cosineHemisphere(u);
        }
        const glm::vec3 wi = local.frame.toWorld(wiLocal);
        // Microfacet reflections below the horizon are the lobe's masking loss: absorbed.
        if (wiLocal.z <= 0.0f || glm::dot(wi, local.frontNormal) <= 0.0f) return std::nullopt;
        // Weight by the density of the whole mixture (one-sample MIS over the two lobes).
        const float pdf = pdfLocal(pSpecular, local.wo, wiLocal);
        if (!(pdf > 0.0f)) return std::nullopt;
        return BsdfSample{wi, evalLocal(lobes, local.wo, wiLocal) / pdf, pdf, false};
    }

    glm::vec3 albedo(const SurfaceInteraction& si) const override { return si.color * albedo_->eval(si.textureCoord()); }
    MaterialPreview preview() const override {
        MaterialPreview preview{MaterialPreview::Model::Glossy, albedo_, specular_};
        preview.roughness = roughness_;
        return preview;
    }

private:
    struct Lobes {
        glm::vec3 diffuse;
        glm::vec3 f0;
    };

    Lobes lookup(const SurfaceInteraction& si) const {
        const TextureCoord coord = si.textureCoord();
        return {si.color * albedo_->eval(coord), specular_->eval(coord)};
    }

    // Probability of sampling the specular lobe, from estimates of both lobes' albedos seen
    // from wo; -1 if the material reflects nothing.
    static float specularProbability(const Lobes& lobes, float cosThetaO) {
        const glm::vec3 fresnel = sampling::fresnelSchlick(lobes.f0, cosThetaO);
        const float specular = luminance(fresnel);
        const float diffuse = luminance(lobes.diffuse * (glm::vec3(1.0f) - fresnel));
        const float total = specular + diffuse;
        return total > 0.0f ? specular / total : -1.0f;
    }

    glm::vec3 evalLocal(const Lobes& lobes, const glm::vec3& wo, const glm::vec3& wi) const {
        const glm::vec3 wh = glm::normalize(wo + wi);
        // f_spec cos_i = F D G2 / (4 cos_o cos_i) * cos_i
        const glm::vec3 specular = sampling::fresnelSchlick(lobes.f0, glm::dot(wo, wh)) *
                                   (sampling::ggx::D(wh, alpha_) * sampling::ggx::G2(wo, wi, alpha_) / (4.0f * wo.z));
        const glm::vec3 transmittedO = glm::vec3(1.0f) - sampling::fresnelSchlick(lobes.f0, wo.z);
        const glm::vec3 transmittedI = glm::vec3(1.0f) - sampling::fresnelSchlick(lobes.f0, wi.z);
        const glm::vec3 diffuse = lobes.diffuse * transmittedO * transmittedI * (kInvPi * wi.z);
        return specular + diffuse;
    }

    float pdfLocal(float pSpecular, const glm::vec3& wo, const glm::vec3& wi) const {
        if (pSpecular < 0.0f) return 0.0f;
        const glm::vec3 wh = glm::normalize(wo + wi);
        // Visible-normal density G1 (wo.wh) D / cos_o, times the reflection Jacobian
        // 1 / (4 wo.wh): the wo.wh factors cancel, which keeps grazing half vectors finite.
        const float specular =
            glm::dot(wo, wh) > 0.0f ? sampling::ggx::G1(wo, alpha_) * sampling::ggx::D(wh, alpha_) / (4.0f * wo.z) : 0.0f;
        return pSpecular * specular + (1.0f - pSpecular) * sampling::cosineHemispherePdf(wi.z);
    }

    std::shared_ptr<Texture> albedo_;
    std::shared_ptr<Texture> specular_;
    float roughness_;
    float alpha_;
};

class MirrorMaterial final : public Material {
public:
    explicit MirrorMaterial(std::shared_ptr<Texture> reflectance) : reflectance_(std::move(reflectance)) {}

    glm::vec3 eval(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return glm::vec3(0.0f); }
    float pdf(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }

    std::optional<BsdfSample> sample(const SurfaceInteraction& si, const glm::vec3& wo, glm::vec2,
                                     float) const override {
        const LocalFrame local(si, wo);
        if (!local.valid) return std::nullopt;
        const glm::vec3 wi = local.frame.toWorld(glm::vec3(-local.wo.x, -local.wo.y, local.wo.z));
        if (glm::dot(wi, local.frontNormal) <= 0.0f) return std::nullopt;
        return BsdfSample{wi, si.color * reflectance_->eval(si.textureCoord()), 1.0f, true};
    }

    bool isDelta() const override { return true; }
    glm::vec3 albedo(const SurfaceInteraction& si) const override { return si.color * reflectance_->eval(si.textureCoord()); }
    MaterialPreview preview() const override { return {MaterialPreview::Model::Mirror, reflectance_}; }

private:
    std::shared_ptr<Texture> reflectance_;
};

// Smooth glass. The geometric normal tells inside from outside (it points out of the shape).
// Reflection or refraction is chosen with the Fresnel reflectance as probability, so both
// weights are just the tints.
//
// Radiance is not scaled by (eta_i / eta_t)^2 on refraction. That factor describes radiance
// compression inside a denser medium; it cancels for every path that enters and leaves the
// same glass, and leaving it out only changes what a camera or emitter placed inside the glass
// sees. Paths keep bounded weights this way.
class DielectricMaterial final : public Material {
public:
    DielectricMaterial(float ior, std::shared_ptr<Texture> reflectance, std::shared_ptr<Texture> transmittance)
        : ior_(ior), reflectance_(std::move(reflectance)), transmittance_(std::move(transmittance)) {}

    glm::vec3 eval(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return glm::vec3(0.0f); }
    float pdf(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }

    std::optional<BsdfSample> sample(const SurfaceInteraction& si, const glm::vec3& wo, glm::vec2,
                                     float uLobe) const override {
        const float cosGeometric = glm::dot(wo, si.geometricNormal);
        if (cosGeometric == 0.0f) return std::nullopt;
        const bool entering = cosGeometric > 0.0f;
        glm::vec3 normal = si.shadingNormal;
        // A shading normal that puts wo on the other side than the geometric normal does
        // cannot decide the interface: fall back to the geometric normal.
        if ((glm::dot(wo, normal) > 0.0f) != entering) normal = si.geometricNormal;
        const glm::vec3 facing = entering ? normal : -normal;  // towards wo
        const float cosO = glm::dot(wo, facing);
        if (!(cosO > 0.0f)) return std::nullopt;

        const float reflectance = sampling::fresnelDielectric(entering ? cosO : -cosO, ior_);
        const TextureCoord coord = si.textureCoord();
        glm::vec3 wi;
        if (uLobe < reflectance) {
            wi = sampling::reflect(wo, facing);
            if ((glm::dot(wi, si.geometricNormal) > 0.0f) != entering) return std::nullopt;
            return BsdfSample{wi, reflectance_->eval(coord), reflectance, true};
        }
        const float eta = entering ? ior_ : 1.0f / ior_;  // n_transmitted / n_incident
        if (!sampling::refract(wo, facing, eta, wi)) return std::nullopt;  // only when reflectance == 1
        if ((glm::dot(wi, si.geometricNormal) < 0.0f) != entering) return std::nullopt;
        return BsdfSample{glm::normalize(wi), si.color * transmittance_->eval(coord), 1.0f - reflectance, true};
    }

    bool isDelta() const override { return true; }
    glm::vec3 albedo(const SurfaceInteraction& si) const override { return si.color * transmittance_->eval(si.textureCoord()); }
    MaterialPreview preview() const override {
        MaterialPreview preview{MaterialPreview::Model::Glass, transmittance_};
        preview.ior = ior_;
        return preview;
    }

private:
    float ior_;  // n_inside / n_outside
    std::shared_ptr<Texture> reflectance_;
    std::shared_ptr<Texture> transmittance_;
};

// A surface that emits on its front side (the side the geometric normal points to) and
// absorbs everything arriving.
class EmissiveMaterial final : public Material {
public:
    EmissiveMaterial(std::shared_ptr<Texture> radiance, float scale) : radiance_(std::move(radiance)), scale_(scale) {}

    glm::vec3 eval(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return glm::vec3(0.0f); }
    float pdf(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }
    std::optional<BsdfSample> sample(const SurfaceInteraction&, const glm::vec3&, glm::vec2, float) const override {
        return std::nullopt;
    }

    glm::vec3 emitted(const SurfaceInteraction& si, const glm::vec3& wo) const override {
        if (glm::dot(si.geometricNormal, wo) <= 0.0f) return glm::vec3(0.0f);
        return scale_ * si.color * radiance_->eval(si.textureCoord());
    }

    glm::vec3 albedo(const SurfaceInteraction&) const override { return glm::vec3(0.0f); }
    MaterialPreview preview() const override {
        MaterialPreview preview{MaterialPreview::Model::Emissive, radiance_};
        preview.emissionScale = scale_;
        return preview;
    }

private:
    std::shared_ptr<Texture> radiance_;
    float scale_;
};

}  // namespace

void registerBuiltinMaterials(Registrar& registrar) {
    registrar.add<Material>("diffuse", "Lambertian reflector", [](const Properties& p, HostServices& s) {
        return std::make_shared<DiffuseMaterial>(s.getTexture(p, "albedo", glm::vec3(0.5f)));
    });
    registrar.add<Material>(
        "glossy", "GGX specular layer with Schlick Fresnel over a diffuse base", [](const Properties& p, HostServices& s) {
            auto albedo = s.getTexture(p, "albedo", glm::vec3(0.5f));
            auto specular = s.getTexture(p, "specular", glm::vec3(0.04f));
            const float roughness = p.get<float>("roughness", 0.3f, Range::unit());
            return std::make_shared<GlossyMaterial>(std::move(albedo), std::move(specular), roughness);
        });
    registrar.add<Material>("mirror", "perfect specular reflector", [](const Properties& p, HostServices& s) {
        return std::make_shared<MirrorMaterial>(s.getTexture(p, "reflectance", glm::vec3(1.0f)));
    });
    registrar.add<Material>("dielectric", "smooth glass", [](const Properties& p, HostServices& s) {
        const float ior = p.get<float>("ior", 1.5f, Range::positive());
        auto reflectance = s.getTexture(p, "reflectance", glm::vec3(1.0f));
        auto transmittance = s.getTexture(p, "transmittance", glm::vec3(1.0f));
        return std::make_shared<DielectricMaterial>(ior, std::move(reflectance), std::move(transmittance));
    });
    registrar.add<Material>("emissive", "emits on its front side, absorbs all light", [](const Properties& p,
                                                                                           HostServices& s) {
        auto radiance = s.getTexture(p, "radiance", glm::vec3(1.0f));
        const float scale = p.get<float>("scale", 1.0f, Range::nonNegative());
        return std::make_shared<EmissiveMaterial>(std::move(radiance), scale);
    });
}

}  // namespace engine

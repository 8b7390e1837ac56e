// Built-in cameras: "perspective" (pinhole or thin lens) and "orthographic".

#include "builtins.h"
#include "render/sampling.h"

#include <engine/camera.h>

#include <cmath>

namespace engine {
namespace {

// The camera's orthonormal basis from the scene file's from / to / up.
struct ViewBasis {
    glm::vec3 origin, forward, right, up;
    float distance;  // |to - from|
};

ViewBasis viewBasis(const Properties& p) {
    ViewBasis basis;
    basis.origin = p.get<glm::vec3>("from", {0.0f, 0.0f, 5.0f});
    const glm::vec3 to = p.get<glm::vec3>("to", {0.0f, 0.0f, 0.0f});
    const glm::vec3 up = p.get<glm::vec3>("up", {0.0f, 1.0f, 0.0f});
    const glm::vec3 view = to - basis.origin;
    basis.distance = glm::length(view);
    if (!(basis.distance > 0.0f)) throw p.error("to", "must differ from \"from\": the view direction is undefined");
    basis.forward = view / basis.distance;
    const float upLength = glm::length(up);
    if (!(upLength > 0.0f)) throw p.error("up", "must not be the zero vector");
    const glm::vec3 side = glm::cross(basis.forward, up / upLength);
    // sin of the angle between up and the view direction: the roll is undefined near 0.
    if (!(glm::length(side) > 1e-4f)) throw p.error("up", "must not be parallel to the view direction (to - from)");
    basis.right = glm::normalize(side);
    basis.up = glm::cross(basis.right, basis.forward);
    return basis;
}

// Film position (0, 0) top-left .. (1, 1) bottom-right to [-1, 1]^2 with y up.
glm::vec2 screen(const CameraSample& sample) { return {2.0f * sample.film.x - 1.0f, 1.0f - 2.0f * sample.film.y}; }

class PerspectiveCamera final : public Camera {
public:
    enum class FovAxis { X, Y, Diagonal };

    PerspectiveCamera(ViewBasis basis, float fovDegrees, FovAxis axis, float apertureRadius, float focusDistance)
        : basis_(basis), tanHalfFov_(std::tan(0.5f * radians(fovDegrees))), axis_(axis),
          apertureRadius_(apertureRadius), focusDistance_(focusDistance) {}

    Ray generateRay(const CameraSample& sample, float aspect) const override {
        const glm::vec2 tanHalf = tanHalfExtent(aspect);
        const glm::vec2 s = screen(sample);
        // The point on the image plane one unit in front: its forward component is 1.
        const glm::vec3 direction = basis_.forward + s.x * tanHalf.x * basis_.right + s.y * tanHalf.y * basis_.up;
        Ray ray;
        ray.origin = basis_.origin;
        if (apertureRadius_ > 0.0f) {
            // Thin lens: every ray through a lens point meets the pinhole ray on the plane of
            // focus, which is perpendicular to the view direction.
            const glm::vec3 focus = basis_.origin + focusDistance_ * direction;
            const glm::vec2 lens = apertureRadius_ * sampling::concentricDisk(sample.lens);
            ray.origin += lens.x * basis_.right + lens.y * basis_.up;
            ray.direction = glm::normalize(focus - ray.origin);
        } else {
            ray.direction = glm::normalize(direction);
        }
        return ray;
    }

    float pixelSpreadAngle(int imageWidth, int imageHeight) const override {
        if (imageWidth <= 0 || imageHeight <= 0) return 0.0f;
        const float tanHalfY = tanHalfExtent(float(imageWidth) / float(imageHeight)).y;
        return std::atan(2.0f * tanHalfY / float(imageHeight));
    }

private:
    // tan of half the horizontal and vertical field of view for width / height = aspect.
    glm::vec2 tanHalfExtent(float aspect) const {
        switch (axis_) {
            case FovAxis::X: return {tanHalfFov_, tanHalfFov_ / aspect};
            case FovAxis::Y: return {tanHalfFov_ * aspect, tanHalfFov_};
            case FovAxis::Diagonal: {
                const float diagonal = std::sqrt(1.0f + aspect * aspect);
                return {tanHalfFov_ * aspect / diagonal, tanHalfFov_ / diagonal};
            }
        }
        return {tanHalfFov_ * aspect, tanHalfFov_};
    }

    ViewBasis basis_;
    float tanHalfFov_;
    FovAxis axis_;
    float apertureRadius_;
    float focusDistance_;
};

class OrthographicCamera final : public Camera {
public:
    OrthographicCamera(ViewBasis basis, float height) : basis_(basis), height_(height) {}

    Ray generateRay(const CameraSample& sample, float aspect) const override {
        const glm::vec2 s = 0.5f * height_ * screen(sample);
        Ray ray;
        ray.origin = basis_.origin + s.x * aspect * basis_.right + s.y * basis_.up;
        ray.direction = basis_.forward;
        return ray;
    }

    float pixelSpreadAngle(int, int) const override { return 0.0f; }
    float pixelWidth(int imageHeight) const override { return imageHeight > 0 ? height_ / float(imageHeight) : 0.0f; }

private:
    ViewBasis basis_;
    float height_;  // world units across the image height
};

}  // namespace

void registerBuiltinCameras(Registrar& registrar) {
    registrar.add<Camera>("perspective", "pinhole or thin-lens perspective camera", [](const Properties& p,
                                                                                      HostServices&) {
        const ViewBasis basis = viewBasis(p);
        const float fov = p.get<float>("fov", 40.0f, Range{0.0, 180.0, true});
        if (!(fov < 180.0f)) throw p.error("fov", "must be less than 180 degrees");
        const std::string axisName = p.getEnum("fov_axis", "y", {"y", "x", "diagonal"});
        const auto axis = axisName == "x"   ? PerspectiveCamera::FovAxis::X
                          : axisName == "y" ? PerspectiveCamera::FovAxis::Y
                                            : PerspectiveCamera::FovAxis::Diagonal;
        const float aperture = p.get<float>("aperture_radius", 0.0f, Range::nonNegative());
        const float focus = p.get<float>("focus_distance", basis.distance, Range::positive());
        return std::make_shared<PerspectiveCamera>(basis, fov, axis, aperture, focus);
    });
    registrar.add<Camera>("orthographic", "parallel projection", [](const Properties& p, HostServices&) {
        const ViewBasis basis = viewBasis(p);
        return std::make_shared<OrthographicCamera>(basis, p.get<float>("height", 2.0f, Range::positive()));
    });
}

}  // namespace engine

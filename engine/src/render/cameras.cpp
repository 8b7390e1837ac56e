// Built-in cameras: "perspective" (pinhole or thin lens) and "orthographic".

#include "builtins.h"
#include "render/sampling.h"

#include <engine/camera.h>

#include <cmath>

namespace engine {

// The generic eye frame and projection, from the rays a camera generates: the centre ray
// gives the origin and view direction, a ray above it the up direction (parallel cameras
// differ in origin, pinholes in direction).
glm::mat4 Camera::parentFromEye() const {
    const Ray centre = generateRay({glm::vec2(0.5f), glm::vec2(0.5f)}, 1.0f);
    const Ray above = generateRay({glm::vec2(0.5f, 0.25f), glm::vec2(0.5f)}, 1.0f);
    const glm::vec3 forward = glm::normalize(centre.direction);
    const glm::vec3 upward = (above.origin - centre.origin) + (glm::normalize(above.direction) - forward);
    const glm::vec3 up = glm::normalize(upward - glm::dot(upward, forward) * forward);
    glm::mat4 frame(1.0f);
    frame[0] = glm::vec4(glm::cross(forward, up), 0.0f);
    frame[1] = glm::vec4(up, 0.0f);
    frame[2] = glm::vec4(-forward, 0.0f);
    frame[3] = glm::vec4(centre.origin, 1.0f);
    return frame;
}

namespace {

// OpenGL's perspective projection for tan of half the horizontal and vertical field of view.
glm::mat4 perspectiveProjection(glm::vec2 tanHalf, float near, float far) {
    glm::mat4 p(0.0f);
    p[0][0] = 1.0f / tanHalf.x;
    p[1][1] = 1.0f / tanHalf.y;
    p[2][2] = -(far + near) / (far - near);
    p[2][3] = -1.0f;
    p[3][2] = -2.0f * far * near / (far - near);
    return p;
}

glm::mat4 orthographicProjection(glm::vec2 halfExtent, float near, float far) {
    glm::mat4 p(1.0f);
    p[0][0] = 1.0f / halfExtent.x;
    p[1][1] = 1.0f / halfExtent.y;
    p[2][2] = -2.0f / (far - near);
    p[3][2] = -(far + near) / (far - near);
    return p;
}

}  // namespace

glm::mat4 Camera::projection(float aspect, float near, float far) const {
    const glm::mat4 eyeFromParent = glm::inverse(parentFromEye());
    struct EyeRay {
        glm::vec3 origin, direction;
    };
    auto eyeRay = [&](glm::vec2 film) {
        const Ray ray = generateRay({film, glm::vec2(0.5f)}, aspect);
        return EyeRay{glm::vec3(eyeFromParent * glm::vec4(ray.origin, 1.0f)), glm::mat3(eyeFromParent) * ray.direction};
    };
    const EyeRay centre = eyeRay({0.5f, 0.5f}), right = eyeRay({1.0f, 0.5f}), top = eyeRay({0.5f, 0.0f});
    const bool parallel =
        glm::length(glm::cross(glm::normalize(right.direction), glm::normalize(centre.direction))) < 1e-6f;
    if (parallel) return orthographicProjection({right.origin.x, top.origin.y}, near, far);
    return perspectiveProjection({right.direction.x / -right.direction.z, top.direction.y / -top.direction.z}, near, far);
}

namespace {

// The eye frame of a view basis (see Camera::parentFromEye).
glm::mat4 eyeFrame(const glm::vec3& origin, const glm::vec3& forward, const glm::vec3& right, const glm::vec3& up) {
    glm::mat4 frame(1.0f);
    frame[0] = glm::vec4(right, 0.0f);
    frame[1] = glm::vec4(up, 0.0f);
    frame[2] = glm::vec4(-forward, 0.0f);
    frame[3] = glm::vec4(origin, 1.0f);
    return frame;
}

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

    glm::mat4 parentFromEye() const override { return eyeFrame(basis_.origin, basis_.forward, basis_.right, basis_.up); }
    glm::mat4 projection(float aspect, float near, float far) const override {
        return perspectiveProjection(tanHalfExtent(aspect), near, far);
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

    glm::mat4 parentFromEye() const override { return eyeFrame(basis_.origin, basis_.forward, basis_.right, basis_.up); }
    glm::mat4 projection(float aspect, float near, float far) const override {
        return orthographicProjection({0.5f * height_ * aspect, 0.5f * height_}, near, far);
    }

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

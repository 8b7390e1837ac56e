#include "camera_controller.h"

#include <engine/document.h>
#include <engine/properties.h>

#include <algorithm>
#include <cmath>

namespace viewer {

namespace {

constexpr float kMaxPitch = 89.0f * engine::kPi / 180.0f;

// Unit vector from the target towards the eye.
glm::vec3 orbitDirection(float yaw, float pitch) {
    return {std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw)};
}

engine::Value vec3Value(const glm::vec3& v) {
    return engine::Value::makeArray(
        {engine::Value::makeNumber(v.x), engine::Value::makeNumber(v.y), engine::Value::makeNumber(v.z)});
}

}  // namespace

void CameraController::reset(std::shared_ptr<const engine::Camera> camera, const glm::mat4& worldFromCamera, float aspect,
                             const engine::Bounds3& sceneBounds) {
    sceneCamera_ = std::move(camera);
    sceneWorldFromCamera_ = worldFromCamera;
    detached_ = false;
    const glm::mat4 worldFromEye = worldFromCamera * sceneCamera_->parentFromEye();
    const glm::vec3 eye(worldFromEye[3]);
    const glm::vec3 forward = glm::normalize(-glm::vec3(worldFromEye[2]));
    sceneScale_ = sceneBounds.empty() ? 1.0f : std::max(glm::length(sceneBounds.extent()), 1e-3f);
    // The target: where the view direction passes closest to the scene's centre, at least a
    // little in front of the eye.
    const glm::vec3 centre = sceneBounds.empty() ? eye + forward : sceneBounds.center();
    distance_ = std::max(glm::dot(centre - eye, forward), 0.05f * sceneScale_);
    target_ = eye + distance_ * forward;
    const glm::vec3 back = -forward;
    pitch_ = std::clamp(std::asin(std::clamp(back.y, -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
    yaw_ = std::atan2(back.x, back.z);
    // The field of view as the camera projects at this aspect, measured vertically.
    const glm::mat4 projection = sceneCamera_->projection(aspect, 0.1f, 10.0f);
    orthographic_ = projection[3][3] == 1.0f;
    if (orthographic_) {
        height_ = 2.0f / projection[1][1];
    } else {
        fovY_ = 2.0f * std::atan(1.0f / projection[1][1]) * 180.0f / engine::kPi;
    }
    changed();
    detached_ = false;
}

void CameraController::changed() {
    detached_ = true;
    ++revision_;
}

glm::vec3 CameraController::eye() const { return target_ + distance_ * orbitDirection(yaw_, pitch_); }
glm::vec3 CameraController::forward() const { return -orbitDirection(yaw_, pitch_); }

void CameraController::orbit(glm::vec2 delta, float viewHeight) {
    const float radiansPerPixel = engine::kPi / std::max(viewHeight, 1.0f);
    yaw_ -= delta.x * radiansPerPixel;
    pitch_ = std::clamp(pitch_ + delta.y * radiansPerPixel, -kMaxPitch, kMaxPitch);
    changed();
}

void CameraController::look(glm::vec2 delta, float viewHeight) {
    const glm::vec3 fixedEye = eye();
    const float radiansPerPixel = 0.5f * engine::kPi / std::max(viewHeight, 1.0f);
    yaw_ -= delta.x * radiansPerPixel;
    pitch_ = std::clamp(pitch_ + delta.y * radiansPerPixel, -kMaxPitch, kMaxPitch);
    target_ = fixedEye - distance_ * orbitDirection(yaw_, pitch_);
    changed();
}

void CameraController::pan(glm::vec2 delta, float viewHeight) {
    // The target moves with the pointer: one pixel is the world size of a pixel at the target.
    const float worldPerPixel = (orthographic_ ? height_ : 2.0f * distance_ * std::tan(0.5f * engine::radians(fovY_))) /
                                std::max(viewHeight, 1.0f);
    const glm::vec3 f = forward();
    const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0.0f, 1.0f, 0.0f)));
    const glm::vec3 up = glm::cross(right, f);
    target_ += worldPerPixel * (-delta.x * right + delta.y * up);
    changed();
}

void CameraController::dolly(float steps) {
    const float factor = std::pow(0.85f, steps);
    if (orthographic_) {
        height_ = std::clamp(height_ * factor, 1e-4f * sceneScale_, 1e3f * sceneScale_);
    } else {
        distance_ = std::clamp(distance_ * factor, 1e-4f * sceneScale_, 1e3f * sceneScale_);
    }
    changed();
}

void CameraController::fly(glm::vec3 rightUpForward) {
    const glm::vec3 f = forward();
    const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0.0f, 1.0f, 0.0f)));
    target_ += rightUpForward.x * right + rightUpForward.y * glm::vec3(0.0f, 1.0f, 0.0f) + rightUpForward.z * f;
    changed();
}

void CameraController::frame(const engine::Bounds3& bounds) {
    if (bounds.empty()) return;
    const float radius = std::max(0.5f * glm::length(bounds.extent()), 1e-4f);
    target_ = bounds.center();
    if (orthographic_) {
        height_ = 2.2f * radius;
        distance_ = 3.0f * radius;
    } else {
        distance_ = 1.1f * radius / std::sin(0.5f * engine::radians(fovY_));
    }
    changed();
}

std::shared_ptr<const engine::Camera> CameraController::camera() const {
    if (!detached_) return sceneCamera_;
    if (built_ && builtRevision_ == revision_) return built_;
    engine::Value object = engine::Value::makeObject();
    object.set("type", engine::Value::makeString(orthographic_ ? "orthographic" : "perspective"));
    object.set("from", vec3Value(eye()));
    object.set("to", vec3Value(target_));
    object.set("up", vec3Value({0.0f, 1.0f, 0.0f}));
    if (orthographic_) {
        object.set("height", engine::Value::makeNumber(height_));
    } else {
        object.set("fov", engine::Value::makeNumber(fovY_));
        object.set("fov_axis", engine::Value::makeString("y"));
    }
    engine::BasicHostServices services(registry_);
    const engine::Properties properties(std::move(object), "viewer camera", {});
    built_ = std::static_pointer_cast<const engine::Camera>(registry_.create(engine::Category::Camera, properties, services));
    builtRevision_ = revision_;
    return built_;
}

glm::mat4 CameraController::worldFromCamera() const { return detached_ ? glm::mat4(1.0f) : sceneWorldFromCamera_; }

}  // namespace viewer

#pragma once

// The viewer's interactive camera: orbit / pan / dolly around a target, or fly with WASD.
// Until the user moves, the view is the scene camera itself (so that what the viewer shows
// and hands to the offline renderer is exactly the scene's view); after that it is a camera
// made through the registry ("perspective" or "orthographic") from the controller's state,
// which both backends then use.

#include <engine/camera.h>
#include <engine/registry.h>
#include <engine/scene.h>

#include <memory>

namespace viewer {

enum class NavigationMode { Orbit, Fly };

class CameraController {
public:
    explicit CameraController(const engine::Registry& registry) : registry_(registry) {}

    // Takes over a scene camera's view as seen at `worldFromCamera` (its node's transform).
    // aspect is the window's width / height, used to read the camera's vertical field of view.
    void reset(std::shared_ptr<const engine::Camera> camera, const glm::mat4& worldFromCamera, float aspect,
               const engine::Bounds3& sceneBounds);

    // Mouse motion in pixels of a window `viewHeight` pixels high.
    void orbit(glm::vec2 deltaPixels, float viewHeight);
    void pan(glm::vec2 deltaPixels, float viewHeight);
    void dolly(float steps);  // > 0 towards the target (one scroll notch = 1)
    // Looks around from the eye (fly mode's mouse look).
    void look(glm::vec2 deltaPixels, float viewHeight);
    // Moves eye and target along the view's right, up and forward axes, in scene units.
    void fly(glm::vec3 rightUpForward);
    // Puts the whole of `bounds` in view from the current direction.
    void frame(const engine::Bounds3& bounds);

    NavigationMode mode = NavigationMode::Orbit;

    // The camera to draw with and its placement. Throws engine::Error only for states the
    // camera factories refuse, which the controller's limits prevent.
    std::shared_ptr<const engine::Camera> camera() const;
    glm::mat4 worldFromCamera() const;
    // True once the user has moved away from the scene camera.
    bool detached() const { return detached_; }
    // Increases whenever the view changes (the offline view restarts its accumulation).
    std::uint64_t revision() const { return revision_; }

    glm::vec3 eye() const;
    glm::vec3 target() const { return target_; }
    glm::vec3 forward() const;
    // A scene-size unit for movement speeds.
    float sceneScale() const { return sceneScale_; }

private:
    void changed();

    const engine::Registry& registry_;
    std::shared_ptr<const engine::Camera> sceneCamera_;
    glm::mat4 sceneWorldFromCamera_{1.0f};
    mutable std::shared_ptr<const engine::Camera> built_;  // made from the state below on demand
    mutable std::uint64_t builtRevision_ = ~0ull;
    bool detached_ = false;
    std::uint64_t revision_ = 0;

    glm::vec3 target_{0.0f};
    float distance_ = 5.0f;
    float yaw_ = 0.0f, pitch_ = 0.0f;  // radians; the eye sits at target + distance * dir(yaw, pitch)
    bool orthographic_ = false;
    float fovY_ = 40.0f;               // degrees (perspective)
    float height_ = 2.0f;              // world units across the image (orthographic)
    float sceneScale_ = 1.0f;
};

}  // namespace viewer

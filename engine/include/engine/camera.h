#pragma once

#include <engine/api.h>
#include <engine/math.h>
#include <engine/registry.h>

namespace engine {

struct CameraSample {
    glm::vec2 film{0.5f};  // [0,1]^2 over the image; (0,0) is the top-left corner
    glm::vec2 lens{0.5f};  // [0,1)^2, for depth of field
};

class ENGINE_API Camera : public SceneObject {
public:
    static constexpr Category kCategory = Category::Camera;

    // A ray in the camera's parent space (world space unless the camera follows a node),
    // with unit direction. aspect = width / height.
    virtual Ray generateRay(const CameraSample& sample, float aspect) const = 0;
    // Angle between the rays of neighbouring pixels at the image centre, for texture
    // footprints (0: orthographic). The width matters to cameras whose field of view is
    // measured across the width or the diagonal.
    virtual float pixelSpreadAngle(int imageWidth, int imageHeight) const = 0;
    // Width in world units of one pixel at distance 0 (orthographic cameras; else 0).
    virtual float pixelWidth(int /*imageHeight*/) const { return 0.0f; }
};

}  // namespace engine

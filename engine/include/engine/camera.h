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

    // For rasterizing backends (the OpenGL viewer), which must put every point where
    // generateRay sees it. The eye frame in the camera's parent space: origin at the centre of
    // projection (the pinhole; the film centre of an orthographic camera), -z along the view
    // direction, +y up and +x right on the film. Thin lenses are drawn as their pinhole.
    virtual glm::mat4 parentFromEye() const;
    // OpenGL clip space from eye space for an image of width / height = aspect, with depth
    // near..far (eye-space distances along -z) mapped to [-1, 1]. The point generateRay sees
    // at film (fx, fy) lands at NDC (2 fx - 1, 1 - 2 fy): film (0, 0), the top-left corner,
    // is NDC (-1, 1). The defaults derive both from generateRay at a few film points, so
    // any pinhole or parallel camera works; the built-in cameras override them exactly.
    virtual glm::mat4 projection(float aspect, float near, float far) const;
};

}  // namespace engine

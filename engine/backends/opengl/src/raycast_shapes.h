#pragma once

// Shapes drawn by ray-casting their GLSL (RasterShape::shaderShape) in a fragment shader over their
// bounding box, and the unit cube that box is drawn from.

#include "program_cache.h"

#include <engine/geometry.h>
#include <engine/raster.h>
#include <engine/scene.h>

#include <cstdint>
#include <memory>
#include <unordered_map>

namespace engine::gl {

struct RaycastShape {
    std::shared_ptr<const Shape> shape;  // held: the cache is keyed by its address
    ShaderShape shader;
    Bounds3 bounds;  // local
    std::uint64_t lastUsed = 0;
    // ShaderShape::data as a texture buffer (0 when it has none); freed by RaycastShapes.
    GLuint dataBuffer = 0, dataTexture = 0;
};

// What raycast.frag.glsl writes: shaded colour, coverage only, or depth only.
enum class RaycastMode { Shade = 0, Mask = 1, Shadow = 2 };

class RaycastShapes {
public:
    RaycastShapes();
    ~RaycastShapes();
    RaycastShapes(const RaycastShapes&) = delete;
    RaycastShapes& operator=(const RaycastShapes&) = delete;

    // enabled, costly: the frame's DrawOptions::raycast and raycastCostly.
    void beginFrame(std::uint64_t frame, bool enabled, bool costly) { frame_ = frame, enabled_ = enabled, costly_ = costly; }
    // The ray-cast form of a shape, or null if it has none (or ray-casting is off this frame, or
    // the shape is costly and costly shapes are off).
    RaycastShape* find(const std::shared_ptr<const Shape>& shape);

    // Draws a ray-cast shape's bounding box with its program (in use, with the camera's or
    // the light's uniforms set): back faces only, so that the box also covers the view when
    // the eye is inside it. `materialSlot`: the slot whose hits to draw (ShaderShape::
    // materialSlots), -1 for all.
    void draw(const ShadingProgram& program, const RaycastShape& entry, const Instance& instance,
              const glm::mat4& clipFromWorld, RaycastMode mode, int materialSlot = -1) const;

    void dropUnused();
    std::size_t size() const { return shapes_.size(); }

private:
    std::unordered_map<const Shape*, RaycastShape> shapes_;
    GLuint cubeVao_ = 0, cubeVertices_ = 0, cubeIndices_ = 0;  // the unit cube, outward winding
    std::uint64_t frame_ = 0;
    bool enabled_ = true;
    bool costly_ = false;
};

}  // namespace engine::gl

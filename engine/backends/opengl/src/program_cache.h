#pragma once

// The shading programs: scene.frag.glsl per material source and raycast.frag.glsl per shape
// and material source, compiled on first use, with the locations of their uniform arrays
// resolved once per program so that no pass builds "lightPosition[3]" every frame.

#include "engine_gl/scene_renderer.h"
#include "gpu_mesh.h"
#include "engine_gl/shader.h"

#include <engine/geometry.h>
#include <engine/material.h>
#include <engine/raster.h>

#include <array>
#include <filesystem>
#include <string>
#include <unordered_map>

namespace engine::gl {

// The <material> of scene.frag.glsl and raycast.frag.glsl for materials without their own
// RasterMaterial::previewShader: the texture's colour as it is.
extern const std::string kDefaultMaterialSource;

// The texture unit of raycast.frag.glsl's shapeData (ShaderShape::data); units 0-3 are the
// material's and the frame's textures, 4 the skinning palette (assignSamplerUnits in
// program_cache.cpp).
inline constexpr int kShapeDataUnit = 5;

// What a material slot is drawn with: its preview and, from its rasterizer extension, the
// GLSL that colours it.
struct MaterialLook {
    MaterialPreview preview;
    std::optional<MaterialShader> shader;

    explicit MaterialLook(const Material& material);
    MaterialLook() = default;  // the default preview: what light surfaces are drawn with
    // The GLSL the look colours with.
    const std::string& source() const { return shader ? shader->source : kDefaultMaterialSource; }
};

// A program of shading.glsl's family and the locations of its array elements (-1 where the
// program has no such array, e.g. shapeParameters in scene programs).
struct ShadingProgram {
    struct Light {
        GLint position, axis, intensity, shadowLayer, texel, shadowMatrix, depthParams;
    };

    explicit ShadingProgram(ShaderProgram built);

    ShaderProgram program;
    std::array<Light, kMaxDrawnLights> lights;
    std::array<GLint, 9> irradianceSH;
    std::array<GLint, MaterialShader::kMaxParameters> materialParameters;
    std::array<GLint, ShaderShape::kMaxParameters> shapeParameters;
};

class ProgramCache {
public:
    explicit ProgramCache(std::filesystem::path shaderFolder);

    // scene.frag.glsl with `material` at <material>.
    const ShadingProgram& scene(const std::string& material);
    // raycast.frag.glsl with `shape` at <shape> and `material` at <material>. The mask and
    // shadow passes shade nothing: any material source does, the default one.
    const ShadingProgram& raycast(const std::string& shape, const std::string& material = kDefaultMaterialSource);

private:
    std::filesystem::path folder_;
    std::unordered_map<std::string, ShadingProgram> scenePrograms_;
    // Keyed by the shape and material sources joined with a NUL.
    std::unordered_map<std::string, ShadingProgram> raycastPrograms_;
};

}  // namespace engine::gl

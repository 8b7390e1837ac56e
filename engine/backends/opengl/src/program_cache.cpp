#include "program_cache.h"

#include <utility>

namespace engine::gl {

const std::string kDefaultMaterialSource =
    "vec3 materialColor(vec3 worldPosition, vec3 shadingNormal, vec2 uv, vec3 textureColor) { return textureColor; }\n";

MaterialLook::MaterialLook(const Material& material) : preview(material.preview()) {
    if (const RasterMaterial* raster = rasterMaterial(material)) shader = raster->previewShader();
}

namespace {

// The location of uniform name[index]. Appending (rather than operator+ on temporaries)
// also keeps GCC 12 at -O3 from a false -Wrestrict (its bug 105329).
GLint elementLocation(const ShaderProgram& program, const char* name, std::size_t index) {
    std::string element(name);
    element += '[';
    element += std::to_string(index);
    element += ']';
    return program.location(element);
}

template <std::size_t N>
std::array<GLint, N> arrayLocations(const ShaderProgram& program, const char* name) {
    std::array<GLint, N> result;
    for (std::size_t i = 0; i < N; ++i) result[i] = elementLocation(program, name, i);
    return result;
}

// Samplers of different types must never share a unit, even in passes that sample none of
// them (the shadow pass): give each its unit once, when the program is made.
void assignSamplerUnits(const ShaderProgram& program) {
    program.use();
    program.set("colorTexture", 0);
    program.set("specularTexture", 1);
    program.set("shadowMaps", 2);
    program.set("environmentMap", 3);
    program.set("skinPalette", kSkinPaletteUnit);
    program.set("shapeData", kShapeDataUnit);
}

}  // namespace

ShadingProgram::ShadingProgram(ShaderProgram built) : program(std::move(built)) {
    for (std::size_t i = 0; i < lights.size(); ++i)
        lights[i] = {elementLocation(program, "lightPosition", i),    elementLocation(program, "lightAxis", i),
                     elementLocation(program, "lightIntensity", i),   elementLocation(program, "lightShadowLayer", i),
                     elementLocation(program, "lightTexel", i),       elementLocation(program, "lightShadowMatrix", i),
                     elementLocation(program, "lightDepthParams", i)};
    irradianceSH = arrayLocations<9>(program, "irradianceSH");
    materialParameters = arrayLocations<MaterialShader::kMaxParameters>(program, "materialParameters");
    shapeParameters = arrayLocations<ShaderShape::kMaxParameters>(program, "shapeParameters");
    assignSamplerUnits(program);
}

ProgramCache::ProgramCache(std::filesystem::path shaderFolder) : folder_(std::move(shaderFolder)) {
    scene(kDefaultMaterialSource);  // the scene's common program, and a check of the files
}

const ShadingProgram& ProgramCache::scene(const std::string& material) {
    auto it = scenePrograms_.find(material);
    if (it == scenePrograms_.end())
        it = scenePrograms_
                 .emplace(material, ShaderProgram(folder_, "scene.vert.glsl", "scene.frag.glsl",
                                                  {{"material", "RasterMaterial::previewShader() source", material}}))
                 .first;
    return it->second;
}

const ShadingProgram& ProgramCache::raycast(const std::string& shape, const std::string& material) {
    std::string key = shape;
    key += '\0';
    key += material;
    auto it = raycastPrograms_.find(key);
    if (it == raycastPrograms_.end())
        it = raycastPrograms_
                 .emplace(std::move(key), ShaderProgram(folder_, "raycast.vert.glsl", "raycast.frag.glsl",
                                                        {{"shape", "RasterShape::shaderShape() source", shape},
                                                         {"material", "RasterMaterial::previewShader() source", material}}))
                 .first;
    return it->second;
}

}  // namespace engine::gl

#pragma once

// The caches the passes of SceneRenderer share, each the one owner of its kind of GPU
// resource, and the frame counter their eviction goes by.

#include "environment_map.h"
#include "mesh_cache.h"
#include "program_cache.h"
#include "raycast_shapes.h"
#include "texture_cache.h"

#include <filesystem>

namespace engine::gl {

struct SceneResources {
    explicit SceneResources(const std::filesystem::path& shaderFolder) : programs(shaderFolder), meshes(stats, raycast) {
        glGenVertexArrays(1, &emptyVao);
    }
    ~SceneResources() { glDeleteVertexArrays(1, &emptyVao); }
    SceneResources(const SceneResources&) = delete;
    SceneResources& operator=(const SceneResources&) = delete;

    // Starts a frame of draw() or drawMask(): what the caches keep is what it uses.
    // time: the scene's, which animated textures are baked at.
    void beginFrame(const DrawOptions& options, double time) {
        ++frame;
        raycast.beginFrame(frame, options.raycast, options.raycastCostly);
        meshes.beginFrame(frame);
        meshes.setGpuSkinning(options.gpuSkinning);
        textures.beginFrame(frame, time);
    }

    // Releases what the frame did not use and counts what stays. Only draw() ends its
    // frames: a mask between two draws evicts nothing.
    void endFrame() {
        meshes.dropUnused();
        raycast.dropUnused();
        textures.dropUnused();
        stats.residentMeshes = meshes.residentMeshes();
        stats.residentPieces = meshes.residentPieces();
        stats.residentTextures = textures.size();
        stats.textureBakes = textures.bakes();
        stats.raycastShapes = raycast.size();
    }

    FrameStats stats;
    std::uint64_t frame = 0;
    ProgramCache programs;
    RaycastShapes raycast;
    MeshCache meshes;
    TextureCache textures;
    EnvironmentMap environment;
    GLuint emptyVao = 0;  // full-screen passes make their vertices in the shader
};

}  // namespace engine::gl

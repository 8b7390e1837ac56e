#pragma once

/* The binary contract between the engine and a plugin library.
 *
 * A plugin exports exactly one C symbol, ENGINE_PLUGIN_ENTRY_NAME, returning a pointer to a
 * static descriptor. The descriptor begins with the contract version and the interface id, at
 * offsets that never change: the host checks both before it calls anything else, so a plugin
 * built against another registration contract is refused with a message instead of crashing.
 * The rest of the descriptor lists the version of every interface the plugin was built
 * against; once the plugin has staged its registrations, the host refuses it if an interface
 * it implements or uses is one the host serves at another version (docs/plugins.md, "Interface
 * versions"). Only fixed-width integers, C strings, function pointers and arrays of plain
 * structs cross this boundary. Plugins normally use ENGINE_PLUGIN() from <engine/plugin.h>. */

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The registration contract: this descriptor and the entry point, register_types, and the C++
 * types registration and every factory see (Registrar, TypeInfo, Properties, Value,
 * HostServices, SceneObject, Error). It continues the numbering of the single ABI version
 * that covered everything before version 6.
 * 6: the descriptor lists the interface versions; entry point engine_plugin_entry;
 *    HostServices gained warn and strictImport (import warnings, --strict-import). */
#define ENGINE_PLUGIN_CONTRACT_VERSION 6u
/* Neither changes with a version: a host recognises a plugin of any contract version. */
#define ENGINE_PLUGIN_INTERFACE_ID "org.fractal-engine.plugin"
#define ENGINE_PLUGIN_ENTRY engine_plugin_entry
#define ENGINE_PLUGIN_DETAIL_STRING(x) #x
#define ENGINE_PLUGIN_DETAIL_NAME(x) ENGINE_PLUGIN_DETAIL_STRING(x)
#define ENGINE_PLUGIN_ENTRY_NAME ENGINE_PLUGIN_DETAIL_NAME(ENGINE_PLUGIN_ENTRY)

/* One version per interface, raised when a change to it could break a plugin built before
 * (docs/plugins.md says what counts). Version 1 of each is the interface as of contract 6.
 * integrator 2: RenderContext lost maxDepth (an integrator reads its own "max_depth").
 * material 2, texture 2: TextureCoord::time and SurfaceInteraction::sceneTime (animated textures).
 * texture 3: Texture::changesOverTime (the viewer bakes animated textures again as time runs).
 * accelerator 2: Accelerator::intersectBatch and occludedBatch (packets of rays).
 * integrator 3: Integrator::radianceBatch (camera rays of a tile traced together).
 * geometry 2, material 3, integrator 4, accelerator 3: TriangleMesh::colors, ShapeHit::color
 * (also in Hit) and SurfaceInteraction::color (a shape's colour per vertex or per primitive
 * tints its material). */
#define ENGINE_GEOMETRY_INTERFACE_VERSION 2u    /* <engine/geometry.h>: Geometry, Shape, TriangleMesh... */
#define ENGINE_MATERIAL_INTERFACE_VERSION 3u    /* <engine/material.h>: Material, BsdfSample... */
#define ENGINE_TEXTURE_INTERFACE_VERSION 3u     /* <engine/texture.h> */
#define ENGINE_LIGHT_INTERFACE_VERSION 1u       /* <engine/light.h>: Light, LightPreview */
#define ENGINE_ENVIRONMENT_INTERFACE_VERSION 1u /* Environment and its Light base: raised with light */
#define ENGINE_CAMERA_INTERFACE_VERSION 1u      /* <engine/camera.h> */
#define ENGINE_INTEGRATOR_INTERFACE_VERSION 4u  /* <engine/integrator.h>: Integrator, RenderContext */
#define ENGINE_ACCELERATOR_INTERFACE_VERSION 3u /* <engine/accelerator.h> */
/* The rasterizer extensions of <engine/raster.h>, which a shape or material may implement.
 * raster.shape 1: tessellate, shaderShape and viewTessellation, formerly Shape's (ABI 5).
 * raster.shape 2: ShaderShape::data (a texture buffer), materialSlots and costly.
 * raster.material 1: previewShader, formerly MaterialPreview::shader (ABI 5).
 * raster.skin 1: skinRest, skinPalette, jointPositions, jointParents (GPU skinning). */
#define ENGINE_RASTER_SHAPE_INTERFACE_VERSION 2u
#define ENGINE_RASTER_MATERIAL_INTERFACE_VERSION 1u
#define ENGINE_RASTER_SKIN_INTERFACE_VERSION 1u
#define ENGINE_SIMULATION_INTERFACE_VERSION 1u  /* <engine/simulation.h>: Simulation, SimulationState, StepContext... */
#define ENGINE_GROUND_INTERFACE_VERSION 1u      /* <engine/ground.h>: Ground::heightAt (terrain under a character's feet) */

typedef struct EnginePluginInterfaceVersion {
    const char* name; /* categoryName() of a core interface, or the kInterface of an extension */
    uint32_t version;
} EnginePluginInterfaceVersion;

/* Every interface of this engine with its version: ENGINE_PLUGIN puts the plugin's copy into
 * its descriptor and the host serves its own. A new interface (a backend extension, say) is
 * one more entry here, named as its C++ type's kInterface, with a version macro beside the
 * others; plugins built before it lack the entry, which matters only to those that use it. */
#define ENGINE_PLUGIN_INTERFACE_VERSIONS                            \
    {"geometry", ENGINE_GEOMETRY_INTERFACE_VERSION},                \
    {"material", ENGINE_MATERIAL_INTERFACE_VERSION},                \
    {"texture", ENGINE_TEXTURE_INTERFACE_VERSION},                  \
    {"light", ENGINE_LIGHT_INTERFACE_VERSION},                      \
    {"environment", ENGINE_ENVIRONMENT_INTERFACE_VERSION},          \
    {"camera", ENGINE_CAMERA_INTERFACE_VERSION},                    \
    {"integrator", ENGINE_INTEGRATOR_INTERFACE_VERSION},            \
    {"accelerator", ENGINE_ACCELERATOR_INTERFACE_VERSION},          \
    {"raster.shape", ENGINE_RASTER_SHAPE_INTERFACE_VERSION},        \
    {"raster.material", ENGINE_RASTER_MATERIAL_INTERFACE_VERSION},  \
    {"raster.skin", ENGINE_RASTER_SKIN_INTERFACE_VERSION},          \
    {"simulation", ENGINE_SIMULATION_INTERFACE_VERSION},            \
    {"ground", ENGINE_GROUND_INTERFACE_VERSION}

/* Opaque handle to the host's registrar, valid only during register_types. */
typedef struct EngineRegistrarHandle EngineRegistrarHandle;

/* Registers the plugin's factories. Returns 0 on success; on failure it returns non-zero
 * after writing a NUL-terminated reason into error (at most error_size bytes). */
typedef int (*EngineRegisterTypesFn)(EngineRegistrarHandle* registrar, char* error,
                                     uint32_t error_size);

typedef struct EnginePluginDescriptor {
    /* Never moved, for any contract version: */
    uint32_t contract_version; /* ENGINE_PLUGIN_CONTRACT_VERSION the plugin was built with */
    const char* interface_id;  /* ENGINE_PLUGIN_INTERFACE_ID */
    /* The rest as of contract version 6: */
    const char* name;          /* the plugin's name, e.g. "mesh" */
    const char* description;   /* one line for --list-plugins */
    EngineRegisterTypesFn register_types;
    const EnginePluginInterfaceVersion* interfaces; /* ENGINE_PLUGIN_INTERFACE_VERSIONS as built */
    uint32_t interface_count;
} EnginePluginDescriptor;

typedef const EnginePluginDescriptor* (*EnginePluginEntryFn)(void);

#ifdef __cplusplus
}
#endif

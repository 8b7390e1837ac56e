#pragma once

/* The binary contract between the engine and a plugin library.
 *
 * A plugin exports exactly one C symbol, ENGINE_PLUGIN_ENTRY_NAME, returning a pointer to a
 * static descriptor. The host checks abi_version and interface_id before it calls anything
 * else, so a plugin built against another engine is refused with a message instead of
 * crashing. Only fixed-width integers, C strings and function pointers cross this boundary.
 * Plugins normally use ENGINE_PLUGIN() from <engine/plugin.h> rather than this header. */

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 2: Camera, Material, Texture and Light gained the virtual functions rasterizing backends use
 *    (parentFromEye/projection, preview, resolution, preview). */
/* 3: HostServices gained getMaterial (materials by name or inline for composite geometry). */
/* 4: MaterialPreview gained `shader` (per-fragment colour GLSL) and Shape gained the optional
 *    view-dependent tessellation (viewTessellation) rasterizing backends call per frame. */
/* 5: Shape::viewTessellation returns pieces (ViewPieces) and ShapeView gained the view's
 *    frustum and a triangle budget. */
/* 6: Shape's rasterizer hooks (tessellate, shaderShape, viewTessellation) and
 *    MaterialPreview::shader moved into the extension interfaces of <engine/raster.h>, which
 *    have versions of their own (ENGINE_RASTER_*_INTERFACE_VERSION); Shape gained topologyId. */
#define ENGINE_PLUGIN_ABI_VERSION 6u
#define ENGINE_PLUGIN_INTERFACE_ID "org.fractal-engine.plugin/1"
#define ENGINE_PLUGIN_ENTRY_NAME "engine_plugin_entry_v1"

/* Opaque handle to the host's registrar, valid only during register_types. */
typedef struct EngineRegistrarHandle EngineRegistrarHandle;

/* Registers the plugin's factories. Returns 0 on success; on failure it returns non-zero
 * after writing a NUL-terminated reason into error (at most error_size bytes). */
typedef int (*EngineRegisterTypesFn)(EngineRegistrarHandle* registrar, char* error,
                                     uint32_t error_size);

typedef struct EnginePluginDescriptor {
    uint32_t abi_version;        /* ENGINE_PLUGIN_ABI_VERSION the plugin was built with */
    const char* interface_id;    /* ENGINE_PLUGIN_INTERFACE_ID */
    const char* name;            /* the plugin's name, e.g. "mesh" */
    const char* description;     /* one line for --list-plugins */
    EngineRegisterTypesFn register_types;
} EnginePluginDescriptor;

typedef const EnginePluginDescriptor* (*EnginePluginEntryFn)(void);

#ifdef __cplusplus
}
#endif

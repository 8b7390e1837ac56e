#pragma once

// Ground: an optional extension of a Geometry that other geometries can stand on (a character's
// feet planted on a terrain). Plugins never reach each other, so a geometry that needs a ground
// creates one through HostServices from its own scene key (an inline geometry object, e.g.
// {"type": "terrain.fractal", ...}) and asks it for heights with engine::ground(geometry);
// the ground knows nothing of who asks, so data flows one way. The heights are in the ground
// geometry's local space, which the asking geometry takes to be its own (the scene places
// both nodes with the same transform; docs/plugins.md#ground).
//
// A change to this interface raises ENGINE_GROUND_INTERFACE_VERSION only, so plugins that
// neither implement nor call it keep loading.

#include <engine/api.h>
#include <engine/geometry.h>

#include <optional>

namespace engine {

class ENGINE_API Ground {
public:
    // Its entry in the plugin's interface versions (ENGINE_GROUND_INTERFACE_VERSION): a plugin
    // whose geometries implement or call it declares registrar.uses<engine::Ground>().
    static constexpr const char* kInterface = "ground";
    virtual ~Ground();

    // The height (y) of the surface above or below (x, z), local space, or nothing where the
    // ground has no surface (outside a terrain's square). The same at every time. Cheap (one
    // call per foot per evaluation) and safe to call from any thread.
    virtual std::optional<float> heightAt(float x, float z) const = 0;
};

inline const Ground* ground(const Geometry& geometry) { return dynamic_cast<const Ground*>(&geometry); }

}  // namespace engine

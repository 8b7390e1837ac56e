// Registers a camera, a geometry and a light, each built against an interface version the
// engine does not serve, and an integrator whose version matches.
#include "built_against.h"

#include <engine/camera.h>
#include <engine/geometry.h>
#include <engine/integrator.h>
#include <engine/light.h>

namespace {

template <class T>
std::shared_ptr<T> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Light>("test_light", "", &createNothing<engine::Light>);
    registrar.add<engine::Geometry>("test_geometry", "", &createNothing<engine::Geometry>);
    registrar.add<engine::Integrator>("test_integrator", "", &createNothing<engine::Integrator>);
    registrar.add<engine::Camera>("test_camera", "", &createNothing<engine::Camera>);
}

}  // namespace

TEST_PLUGIN_BUILT_AGAINST("several_other_versions", registerTypes,
                          {"camera", ENGINE_CAMERA_INTERFACE_VERSION + 1},
                          {"geometry", ENGINE_GEOMETRY_INTERFACE_VERSION + 2},
                          {"integrator", ENGINE_INTEGRATOR_INTERFACE_VERSION},
                          {"light", ENGINE_LIGHT_INTERFACE_VERSION + 3})

#pragma once

// The interactive viewer: a GLFW window with an OpenGL 3.3 core context, the OpenGL backend
// drawing the scene at the timeline's time, navigation, toggles, the status line and the
// offline (Embree) view. docs/viewer.md lists every control.

#include "options.h"

#include <engine/registry.h>
#include <engine/scene.h>

namespace viewer {

// The exit status of main. Throws engine::Error when no window can be opened (no display).
int runWindow(const Options& options, const engine::Scene& scene, const engine::Registry& registry);

}  // namespace viewer

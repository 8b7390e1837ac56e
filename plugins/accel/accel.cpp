// The "accel" plugin: accelerators of the engine's own (docs/acceleration.md), selected with
// "render.accelerator": {"type": "kdtree", ...}.

#include "kdtree.h"
#include "two_level.h"

#include <engine/plugin.h>
#include <engine/properties.h>

#include <memory>
#include <string>

namespace accel {

namespace {

KdTreeParameters readKdTreeParameters(const engine::Properties& properties) {
    KdTreeParameters parameters;
    parameters.traversalCost = properties.get<float>("traversal_cost", parameters.traversalCost, engine::Range::positive());
    parameters.intersectionCost =
        properties.get<float>("intersection_cost", parameters.intersectionCost, engine::Range::positive());
    parameters.emptyBonus = properties.get<float>("empty_bonus", parameters.emptyBonus, engine::Range{0.0, 0.9});
    parameters.leafSize = properties.get<int>("leaf_size", parameters.leafSize, engine::Range{1, KdTreeParameters::kMaxLeafSize});
    parameters.maxDepth = properties.getOptional<int>("max_depth", engine::Range{1, KdTreeParameters::kMaxDepthLimit}).value_or(0);
    return parameters;
}

std::shared_ptr<engine::Accelerator> createKdTree(const engine::Properties& properties, engine::HostServices&) {
    return std::make_shared<TwoLevelAccelerator<KdTree>>(readKdTreeParameters(properties),
                                                         "kd-tree (SAH from sorted events), two levels");
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Accelerator>(
        "kdtree", "SAH kd-tree over triangles, procedural shapes and instances {traversal_cost, intersection_cost, empty_bonus, leaf_size, max_depth}",
        &createKdTree);
}

}  // namespace

}  // namespace accel

ENGINE_PLUGIN("accel", "Spatial structures for ray queries: kd-tree", accel::registerTypes)

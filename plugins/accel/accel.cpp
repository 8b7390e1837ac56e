// The "accel" plugin: accelerators of the engine's own (docs/acceleration.md), selected with
// "render.accelerator": {"type": "kdtree", ...} or {"type": "octree", ...}.

#include "kdtree.h"
#include "octree.h"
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

OctreeParameters readOctreeParameters(const engine::Properties& properties) {
    OctreeParameters parameters;
    parameters.leafSize = properties.get<int>("leaf_size", parameters.leafSize, engine::Range{1, OctreeParameters::kMaxLeafSize});
    parameters.maxDepth = properties.get<int>("max_depth", parameters.maxDepth, engine::Range{1, OctreeParameters::kMaxDepthLimit});
    return parameters;
}

std::shared_ptr<engine::Accelerator> createOctree(const engine::Properties& properties, engine::HostServices&) {
    return std::make_shared<TwoLevelAccelerator<Octree>>(readOctreeParameters(properties), "octree (split at cell centres), two levels");
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Accelerator>(
        "kdtree", "SAH kd-tree over triangles, procedural shapes and instances {traversal_cost, intersection_cost, empty_bonus, leaf_size, max_depth}",
        &createKdTree);
    registrar.add<engine::Accelerator>(
        "octree", "octree over triangles, procedural shapes and instances, front-to-back traversal {leaf_size, max_depth}",
        &createOctree);
}

}  // namespace

}  // namespace accel

ENGINE_PLUGIN("accel", "Spatial structures for ray queries: kd-tree and octree", accel::registerTypes)

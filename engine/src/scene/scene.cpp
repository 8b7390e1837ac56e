// Evaluating the scene graph at a time: transforms, shapes, resolved materials and lights.

#include <engine/raster.h>
#include <engine/scene.h>

#include <algorithm>

namespace engine {

bool Scene::isAnimated() const {
    for (const SceneNode& node : nodes)
        if (!node.animation.empty()) return true;
    for (const auto& geometry : geometries)
        if (geometry && geometry->isAnimated()) return true;
    return false;
}

int Scene::findNode(const std::string& name) const {
    for (std::size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].name == name) return static_cast<int>(i);
    return -1;
}

glm::mat4 Scene::worldFromNode(int node, double time) const {
    if (node < 0 || static_cast<std::size_t>(node) >= nodes.size())
        throw Error("node index " + std::to_string(node) + " is out of range (the scene has " +
                    std::to_string(nodes.size()) + " nodes)");
    glm::mat4 world(1.0f);
    std::size_t depth = 0;
    for (int i = node; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) {
        // A chain longer than the node count can only be a cycle (a Scene built by hand).
        if (++depth > nodes.size() || static_cast<std::size_t>(i) >= nodes.size())
            throw Error("the parent chain of node \"" + nodes[static_cast<std::size_t>(node)].name + "\" is broken");
        const SceneNode& n = nodes[static_cast<std::size_t>(i)];
        world = n.animation.evaluate(n.transform, time).matrix() * world;
    }
    return world;
}

namespace {

// How many material slots a shape's faces use: at least one, and enough for every slot the
// shape, its triangles or the node name.
std::size_t slotCount(const Shape& shape, const SceneNode& node) {
    std::size_t count = std::max<std::size_t>({1, shape.materials.size(), node.materials.size()});
    // A shape a rasterizer may skin (RasterSkin) has its face materials in its rest mesh too:
    // asking it for triangles() would skin it on the CPU in every evaluation.
    const RasterSkin* skin = rasterSkin(shape);
    const std::shared_ptr<const SkinnedMeshRest> rest = skin ? skin->skinRest() : nullptr;
    if (const TriangleMesh* mesh = rest ? &rest->mesh : shape.triangles(); mesh && !mesh->faceMaterials.empty())
        count = std::max<std::size_t>(count, *std::max_element(mesh->faceMaterials.begin(), mesh->faceMaterials.end()) + 1);
    return count;
}

// Every node's world transform at `time`, each computed once from its parent's, and whether
// it is shown. Visibility is inherited: hiding a node hides everything under it.
void nodeWorldTransforms(const Scene& scene, double time, std::vector<glm::mat4>& world, std::vector<char>& shown) {
    const std::vector<SceneNode>& nodes = scene.nodes;
    world.assign(nodes.size(), glm::mat4(1.0f));
    shown.assign(nodes.size(), 0);
    std::vector<char> done(nodes.size(), 0);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (done[i]) continue;
        // Walk up to the first computed ancestor, then fill in downwards.
        std::vector<std::size_t> chain;
        for (int j = static_cast<int>(i); j >= 0 && !done[static_cast<std::size_t>(j)];
             j = nodes[static_cast<std::size_t>(j)].parent) {
            if (chain.size() > nodes.size() || static_cast<std::size_t>(j) >= nodes.size())
                throw Error("the parent chain of node \"" + nodes[i].name + "\" is broken");
            chain.push_back(static_cast<std::size_t>(j));
        }
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const SceneNode& n = nodes[*it];
            const glm::mat4 local = n.animation.evaluate(n.transform, time).matrix();
            if (n.parent >= 0) {
                const auto parent = static_cast<std::size_t>(n.parent);
                world[*it] = world[parent] * local;
                shown[*it] = shown[parent] && n.visible;
            } else {
                world[*it] = local;
                shown[*it] = n.visible;
            }
            done[*it] = 1;
        }
    }
}

// A node's transforms over an open shutter: one entry if it does not move during it.
std::vector<glm::mat4> transformSteps(const std::vector<std::vector<glm::mat4>>& worldSteps, std::size_t node) {
    std::vector<glm::mat4> steps;
    for (const std::vector<glm::mat4>& world : worldSteps) steps.push_back(world[node]);
    if (std::all_of(steps.begin(), steps.end(), [&](const glm::mat4& m) { return m == steps.front(); })) steps.resize(1);
    return steps;
}

// A geometry's shapes over an open shutter (Instance::shapeSteps): one entry if it does not
// change during it, or if its topology does (the shapes' ids differ or are 0), `atFrame`.
std::vector<std::shared_ptr<const Shape>> shapeSteps(const Geometry& geometry, const std::string& geometryName,
                                                     const ShutterSamples& shutter, const std::shared_ptr<const Shape>& atFrame) {
    if (!geometry.isAnimated()) return {atFrame};
    std::vector<std::shared_ptr<const Shape>> steps;
    for (int step = 0; step < shutter.steps; ++step) {
        steps.push_back(geometry.evaluate(shutter.time(step)));
        if (!steps.back())
            throw Error("geometry \"" + geometryName + "\" gave no shape at time " + std::to_string(shutter.time(step)));
    }
    const std::uint64_t topology = steps.front()->topologyId();
    if (std::all_of(steps.begin(), steps.end(), [&](const auto& shape) { return shape == steps.front(); })) return {steps.front()};
    if (topology == 0 || !std::all_of(steps.begin(), steps.end(), [&](const auto& shape) { return shape->topologyId() == topology; }))
        return {atFrame};
    return steps;
}

}  // namespace

EvaluatedScene Scene::evaluate(double time, const std::string& cameraName, const ShutterSamples& shutter) const {
    EvaluatedScene result;
    result.time = time;
    if (shutter.blurs()) result.shutter = shutter;

    // The camera first: a wrong name should fail before any geometry is evaluated.
    if (cameras.empty()) throw Error("the scene has no camera; add one to \"cameras\"");
    const std::string& wanted = cameraName.empty() ? settings.camera : cameraName;
    const SceneCamera* camera = &cameras.front();
    if (!wanted.empty()) {
        auto it = std::find_if(cameras.begin(), cameras.end(), [&](const SceneCamera& c) { return c.name == wanted; });
        if (it == cameras.end()) {
            std::string names;
            for (const SceneCamera& c : cameras) names += (names.empty() ? "" : ", ") + c.name;
            throw Error("unknown camera \"" + wanted + "\"; the scene's cameras are: " + names);
        }
        camera = &*it;
    }
    result.camera = camera->camera.get();
    result.worldFromCamera = camera->node >= 0 ? worldFromNode(camera->node, time) : glm::mat4(1.0f);

    auto defaultMaterialFor = [&](const std::string& what) -> const Material* {
        if (!defaultMaterial)
            throw Error(what + " has no material and the scene has no default material (is a \"diffuse\" material type registered?)");
        return defaultMaterial.get();
    };

    std::vector<glm::mat4> world;
    std::vector<char> shown;
    nodeWorldTransforms(*this, time, world, shown);
    // Over an open shutter: every node's world transform at each sample time.
    std::vector<std::vector<glm::mat4>> worldSteps(shutter.blurs() ? std::size_t(shutter.steps) : 0);
    for (std::size_t step = 0; step < worldSteps.size(); ++step) {
        std::vector<char> unused;
        nodeWorldTransforms(*this, shutter.time(int(step)), worldSteps[step], unused);
    }

    Bounds3 geometryBounds;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const SceneNode& node = nodes[i];
        if (!shown[i] || node.geometry < 0) continue;
        if (static_cast<std::size_t>(node.geometry) >= geometries.size() || !geometries[static_cast<std::size_t>(node.geometry)])
            throw Error("node \"" + node.name + "\" refers to a geometry that does not exist");
        const auto geometryIndex = static_cast<std::size_t>(node.geometry);
        const std::string geometryName =
            geometryIndex < geometryNames.size() ? geometryNames[geometryIndex] : std::to_string(geometryIndex);
        Instance instance;
        instance.shape = geometries[geometryIndex]->evaluate(time);
        if (!instance.shape)
            throw Error("geometry \"" + geometryName + "\" gave no shape at time " + std::to_string(time));
        instance.worldFromLocal = world[i];
        if (shutter.blurs()) {
            instance.worldFromLocalSteps = transformSteps(worldSteps, i);
            instance.shapeSteps = shapeSteps(*geometries[geometryIndex], geometryName, shutter, instance.shape);
        }
        const std::size_t slots = slotCount(*instance.shape, node);
        instance.materialBySlot.reserve(slots);
        for (std::size_t slot = 0; slot < slots; ++slot) {
            const Material* material = nullptr;
            if (node.materials.size() == 1) material = node.materials[0].get();
            else if (slot < node.materials.size()) material = node.materials[slot].get();
            if (!material && slot < instance.shape->materials.size()) material = instance.shape->materials[slot].get();
            if (!material) material = defaultMaterialFor("node \"" + node.name + "\"");
            instance.materialBySlot.push_back(material);
        }
        instance.objectId = static_cast<std::uint32_t>(i + 1);  // 0 means "no object" in the objectid AOV
        geometryBounds.extend(instance.shape->bounds().transformed(instance.worldFromLocal));
        for (const glm::mat4& worldFromLocal : instance.worldFromLocalSteps)
            for (const auto& shape : instance.shapeSteps) geometryBounds.extend(shape->bounds().transformed(worldFromLocal));
        result.instances.push_back(std::move(instance));
    }

    for (const auto& light : lights) result.lights.push_back(light.get());
    if (environment) {
        result.environment = environment.get();
        result.lights.push_back(environment.get());
    }
    for (const auto& light : lights) light->preprocess(geometryBounds);
    if (environment) environment->preprocess(geometryBounds);

    result.bounds = geometryBounds;
    for (std::size_t index = 0; index < result.lights.size(); ++index) {
        std::shared_ptr<const Shape> shape = result.lights[index]->shape();
        if (!shape) continue;
        Instance instance;
        instance.shape = std::move(shape);  // lights are in world space
        instance.materialBySlot = {defaultMaterialFor("light " + std::to_string(index))};
        instance.lightIndex = static_cast<int>(index);
        instance.objectId = 0x80000000u | static_cast<std::uint32_t>(index);
        result.bounds.extend(instance.shape->bounds());
        result.instances.push_back(std::move(instance));
    }
    return result;
}

}  // namespace engine

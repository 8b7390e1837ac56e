// The "shapes" plugin: analytic and simple geometry (see docs/geometry.md for every key).

#include "inline_mesh.h"
#include "primitives.h"
#include "sphere.h"

#include <engine/geometry.h>
#include <engine/plugin.h>
#include <engine/raster.h>
#include <engine/properties.h>

#include <memory>

namespace shapes {

namespace {

using engine::Geometry;
using engine::HostServices;
using engine::Properties;
using engine::Range;

// Shapes are immutable once built, so one shared instance serves every evaluate() and every
// render thread.
std::shared_ptr<Geometry> staticMesh(engine::TriangleMesh mesh) {
    return std::make_shared<engine::StaticGeometry>(std::make_shared<engine::MeshShape>(std::move(mesh)));
}

int readSegments(const Properties& properties) { return properties.get<int>("segments", 64, Range{3, 4096}); }

std::shared_ptr<Geometry> createSphere(const Properties& properties, HostServices&) {
    const float radius = properties.get<float>("radius", 1.0f, Range::positive());
    const glm::vec3 center = properties.get<glm::vec3>("center", glm::vec3(0.0f));
    return std::make_shared<engine::StaticGeometry>(std::make_shared<SphereShape>(center, radius));
}

std::shared_ptr<Geometry> createQuad(const Properties& properties, HostServices&) {
    return staticMesh(makeQuad(properties.get<glm::vec2>("size", glm::vec2(1.0f), Range::positive())));
}

std::shared_ptr<Geometry> createBox(const Properties& properties, HostServices&) {
    return staticMesh(makeBox(properties.get<glm::vec3>("size", glm::vec3(1.0f), Range::positive())));
}

std::shared_ptr<Geometry> createDisk(const Properties& properties, HostServices&) {
    const float radius = properties.get<float>("radius", 1.0f, Range::positive());
    return staticMesh(makeDisk(radius, readSegments(properties)));
}

std::shared_ptr<Geometry> createCylinder(const Properties& properties, HostServices&) {
    const float radius = properties.get<float>("radius", 1.0f, Range::positive());
    const float height = properties.get<float>("height", 1.0f, Range::positive());
    const bool caps = properties.get<bool>("caps", true);
    return staticMesh(makeCylinder(radius, height, readSegments(properties), caps));
}

std::shared_ptr<Geometry> createTriangleMesh(const Properties& properties, HostServices&) {
    return staticMesh(readInlineMesh(properties));
}

void registerTypes(engine::Registrar& registrar) {
    registrar.uses<engine::RasterShape>();  // the sphere is ray-cast in GLSL
    registrar.add<Geometry>("sphere", "exact sphere {radius, center}", &createSphere);
    registrar.add<Geometry>("quad", "rectangle in the xy plane facing +z {size}", &createQuad);
    registrar.add<Geometry>("box", "axis-aligned box {size}", &createBox);
    registrar.add<Geometry>("disk", "disk in the xy plane facing +z {radius, segments}", &createDisk);
    registrar.add<Geometry>("cylinder", "cylinder around the y axis {radius, height, segments, caps}",
                            &createCylinder);
    registrar.add<Geometry>("trianglemesh", "mesh written in the scene {positions, indices, normals, uvs}",
                            &createTriangleMesh);
}

}  // namespace

}  // namespace shapes

ENGINE_PLUGIN("shapes", "Spheres, quads, boxes, disks, cylinders and inline triangle meshes",
              shapes::registerTypes)

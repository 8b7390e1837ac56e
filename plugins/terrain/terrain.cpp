// The "terrain" plugin: fractal landscapes and planets, and a material colouring them by
// altitude and slope (see docs/terrain.md for every key).

#include "altitude_material.h"
#include "heightfield_shape.h"
#include "planet.h"
#include "surface.h"
#include <terrain/terrain_params.h>

#include <engine/geometry.h>
#include <engine/ground.h>
#include <engine/plugin.h>
#include <engine/raster.h>
#include <engine/properties.h>
#include <engine/texture.h>

#include <memory>
#include <optional>
#include <string>

namespace terrain {

namespace {

constexpr int kAutoMeshMaxExponent = 10;  // 1025^2

// A fractal terrain is a ground other geometries can stand on (engine/ground.h): the height of
// the triangulated surface every representation draws, nothing outside the square.
class FractalGeometry final : public engine::StaticGeometry, public engine::Ground {
public:
    FractalGeometry(std::shared_ptr<const engine::Shape> shape, Surface surface)
        : engine::StaticGeometry(std::move(shape)), surface_(std::move(surface)) {}

    std::optional<float> heightAt(float x, float z) const override {
        const double half = 0.5 * surface_.extent(), gx = (x + half) / surface_.spacing(), gy = (z + half) / surface_.spacing();
        if (!(gx >= 0.0 && gx <= surface_.cells() && gy >= 0.0 && gy <= surface_.cells())) return std::nullopt;
        return surface_.interpolatedHeight(gx, gy);
    }

private:
    Surface surface_;
};

std::shared_ptr<engine::Geometry> createFractal(const engine::Properties& properties, engine::HostServices&) {
    const HeightFieldConfig config = readHeightFieldConfig(properties);
    const float extent = properties.get<float>("extent", 64.0f, engine::Range::positive());
    // "auto": a mesh up to 1025^2, where it is as fast and the viewer can draw it directly;
    // above, the height field, whose BVH builds in milliseconds instead of minutes and which
    // needs about 4 bytes per height instead of about 220 (mesh plus BVH; docs/benchmarks.md).
    const std::string representation = properties.getEnum("representation", "auto", {"auto", "mesh", "heightfield"});
    const bool heightField = representation == "heightfield" ||
                             (representation == "auto" && config.fractal.exponent > kAutoMeshMaxExponent);
    auto grid = std::make_shared<HeightGrid>(buildHeightGrid(config, properties));
    Surface surface(std::move(grid), extent, config.fractal.boundary == Boundary::Wrap);
    std::shared_ptr<const engine::Shape> shape;
    if (heightField) shape = std::make_shared<HeightFieldShape>(surface);
    else shape = std::make_shared<engine::MeshShape>(surface.fullMesh());
    return std::make_shared<FractalGeometry>(std::move(shape), std::move(surface));
}

std::shared_ptr<engine::Geometry> createPlanet(const engine::Properties& properties, engine::HostServices&) {
    PlanetParams params;
    params.radius = properties.get<float>("radius", params.radius, engine::Range::positive());
    params.subdivisions = properties.get<int>("subdivisions", params.subdivisions, engine::Range{0, kMaxPlanetSubdivisions});
    params.H = properties.get<double>("H", params.H, engine::Range::positive());
    params.d = properties.get<double>("d", params.d, engine::Range::nonNegative());
    params.seed = readSeed(properties);
    if (const std::optional<float> seaLevel = properties.getOptional<float>("sea_level")) {
        params.ocean = true;
        params.seaLevel = *seaLevel;
    }
    return std::make_shared<engine::StaticGeometry>(std::make_shared<engine::MeshShape>(buildPlanet(params)));
}

std::shared_ptr<engine::Material> createAltitude(const engine::Properties& properties, engine::HostServices&) {
    return createAltitudeMaterial(properties);
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("terrain.fractal",
                                    "diamond-square / fBm / ridged height field {size, H, d, seed, extent, boundary, ...}",
                                    &createFractal);
    registrar.add<engine::Geometry>("terrain.planet",
                                    "midpoint displacement on a subdivided icosahedron {radius, subdivisions, H, d, seed, sea_level}",
                                    &createPlanet);
    registrar.add<engine::Material>("terrain.altitude", "colour by altitude and slope {sea_level, peak, ...}",
                                    &createAltitude);
    registrar.uses<engine::RasterShape>();     // level of detail in the viewer
    registrar.uses<engine::RasterMaterial>();  // the altitude colours in GLSL
    registrar.uses<engine::Texture>();  // the altitude material's preview makes a ConstantTexture
    registrar.uses<engine::Ground>();   // terrain.fractal is a ground for characters' feet
}

}  // namespace

}  // namespace terrain

ENGINE_PLUGIN("terrain", "Fractal terrain (diamond-square, fBm, ridged), planets and altitude colouring",
              terrain::registerTypes)

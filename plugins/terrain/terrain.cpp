// The "terrain" plugin: fractal landscapes and planets, and a material colouring them by
// altitude and slope (see docs/terrain.md for every key).

#include "altitude_material.h"
#include "surface.h"
#include "terrain_params.h"

#include <engine/geometry.h>
#include <engine/plugin.h>
#include <engine/properties.h>

#include <memory>

namespace terrain {

namespace {

std::shared_ptr<engine::Geometry> createFractal(const engine::Properties& properties, engine::HostServices&) {
    const HeightFieldConfig config = readHeightFieldConfig(properties);
    const float extent = properties.get<float>("extent", 64.0f, engine::Range::positive());
    auto grid = std::make_shared<HeightGrid>(buildHeightGrid(config, properties));
    const Surface surface(std::move(grid), extent, config.fractal.boundary == Boundary::Wrap);
    return std::make_shared<engine::StaticGeometry>(std::make_shared<engine::MeshShape>(surface.fullMesh()));
}

std::shared_ptr<engine::Material> createAltitude(const engine::Properties& properties, engine::HostServices&) {
    return createAltitudeMaterial(properties);
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("terrain.fractal",
                                    "diamond-square / fBm / ridged height field {size, H, d, seed, extent, boundary, ...}",
                                    &createFractal);
    registrar.add<engine::Material>("terrain.altitude", "colour by altitude and slope {sea_level, peak, ...}",
                                    &createAltitude);
}

}  // namespace

}  // namespace terrain

ENGINE_PLUGIN("terrain", "Fractal terrain (diamond-square, fBm, ridged), planets and altitude colouring",
              terrain::registerTypes)

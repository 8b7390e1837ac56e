// A well-formed plugin: two types in two categories.
#include <engine/geometry.h>
#include <engine/material.h>
#include <engine/plugin.h>

namespace {

class TestGeometry final : public engine::Geometry {
public:
    std::shared_ptr<const engine::Shape> evaluate(double) const override { return nullptr; }
};

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("test_good", "a geometry from the good test plugin",
                                    [](const engine::Properties&, engine::HostServices&) {
                                        return std::make_shared<TestGeometry>();
                                    });
    registrar.add<engine::Material>("test_good_material", "a material name from the good test plugin",
                                    [](const engine::Properties&, engine::HostServices&) {
                                        return std::shared_ptr<engine::Material>();
                                    });
}

}  // namespace

ENGINE_PLUGIN("good", "The good test plugin", registerTypes)

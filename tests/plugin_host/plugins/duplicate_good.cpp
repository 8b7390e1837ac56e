// Registers a fresh type and one that the "good" test plugin registers too.
#include <engine/geometry.h>
#include <engine/plugin.h>

namespace {

std::shared_ptr<engine::Geometry> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("test_fresh", "a type nobody else registers", &createNothing);
    registrar.add<engine::Geometry>("test_good", "the good plugin's type again", &createNothing);
}

}  // namespace

ENGINE_PLUGIN("duplicate_good", "Registers a type of the good plugin", registerTypes)

// Registers a fresh type, then the same geometry type twice: nothing of it may be committed.
#include <engine/geometry.h>
#include <engine/plugin.h>

namespace {

std::shared_ptr<engine::Geometry> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("test_fresh", "a type nobody else registers", &createNothing);
    registrar.add<engine::Geometry>("test_twice", "first registration", &createNothing);
    registrar.add<engine::Geometry>("test_twice", "second registration", &createNothing);
}

}  // namespace

ENGINE_PLUGIN("duplicate_self", "Registers one type twice", registerTypes)

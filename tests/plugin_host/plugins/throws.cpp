// Registers a type, then fails: the exception must reach the host as a message.
#include <engine/geometry.h>
#include <engine/plugin.h>

#include <stdexcept>

namespace {

std::shared_ptr<engine::Geometry> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("test_fresh", "a type nobody else registers", &createNothing);
    throw std::runtime_error("the GPU driver is too old");
}

}  // namespace

ENGINE_PLUGIN("throws", "Throws during registration", registerTypes)

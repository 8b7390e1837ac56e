// The scene-file form of a CSG tree (docs/csg.md):
//
//   {"type": "csg",
//    "solid": {"op": "difference", "operands": [A, B, ...], <transform>, "material": m},
//    "solids": {"name": node, ...}}
//
// A node is a primitive ({"type": "sphere", "radius": 1, ...}), an operation ({"op": ...,
// "operands": [...]}) or a use of a named solid ({"use": "name"}); any of them may carry
// "translate", "rotate", "scale" and "material".

#include <csg/parse.h>

#include <engine/document.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <optional>
#include <stdexcept>

namespace csg {

namespace {

using engine::Properties;
using engine::Range;

glm::dvec3 readVector(const Properties& p, std::string_view key, glm::vec3 defaultValue, Range range = {}) {
    return glm::dvec3(p.get<glm::vec3>(key, defaultValue, range));
}

// translate * rotate * scale, as scene nodes read them (rotations: Euler degrees, x first,
// or an axis and an angle).
Affine readTransform(const Properties& p) {
    const glm::dvec3 translate = readVector(p, "translate", glm::vec3(0.0f));
    glm::dquat rotate(1.0, 0.0, 0.0, 0.0);
    if (const engine::Value* value = p.getValue("rotate")) {
        if (value->isArray()) {
            const glm::dvec3 r = glm::radians(readVector(p, "rotate", glm::vec3(0.0f)));
            rotate = glm::angleAxis(r.z, glm::dvec3(0, 0, 1)) * glm::angleAxis(r.y, glm::dvec3(0, 1, 0)) *
                     glm::angleAxis(r.x, glm::dvec3(1, 0, 0));
        } else if (value->isObject()) {
            const Properties r = p.getObject("rotate");
            const glm::dvec3 axis(r.getRequired<glm::vec3>("axis"));
            const double angle = r.getRequired<double>("angle");
            if (glm::length(axis) == 0.0) throw r.error("axis", "the rotation axis must not be [0, 0, 0]");
            rotate = glm::angleAxis(glm::radians(angle), glm::normalize(axis));
        } else {
            throw p.error("rotate", "expected [x, y, z] in degrees or {\"axis\": [x, y, z], \"angle\": degrees}");
        }
    }
    glm::dvec3 scale(1.0);
    if (const engine::Value* value = p.getValue("scale")) {
        if (value->isNumber()) scale = glm::dvec3(p.getRequired<double>("scale"));
        else scale = readVector(p, "scale", glm::vec3(1.0f));
        if (scale.x == 0.0 || scale.y == 0.0 || scale.z == 0.0)
            throw p.error("scale", "scale must not be zero (a flattened solid has no volume and cannot be inverted)");
    }
    return Affine::trs(translate, rotate, scale);
}

// The rotation taking +y to the unit vector n.
glm::dquat rotationFromY(const glm::dvec3& n) {
    const glm::dvec3 y(0.0, 1.0, 0.0);
    const glm::dvec3 axis = glm::cross(y, n);
    const double s = glm::length(axis);
    if (s < 1e-12) return n.y > 0.0 ? glm::dquat(1.0, 0.0, 0.0, 0.0) : glm::angleAxis(std::numbers::pi, glm::dvec3(1, 0, 0));
    return glm::angleAxis(std::atan2(s, glm::dot(y, n)), axis / s);
}

class Reader {
public:
    Reader(engine::HostServices& services, std::optional<Properties> library, Solid& solid, ParsedSolid* out)
        : services_(services), library_(std::move(library)), solid_(solid), out_(out) {}

    std::uint32_t node(const Properties& p, const Affine& parent, const engine::Material* inherited,
                       const std::string& inheritedName) {
        const int kinds = int(p.has("type")) + int(p.has("op")) + int(p.has("use"));
        if (kinds != 1)
            throw p.error(std::string("a solid must have exactly one of \"type\" (a primitive: sphere, box, "
                                      "cylinder, cone, torus, halfspace), \"op\" (union, intersection, "
                                      "difference) or \"use\" (a name from \"solids\")") +
                          (kinds == 0 ? "" : "; this one has several"));
        const Affine transform = parent * readTransform(p);

        // The outermost material wins: a material on an operation paints every face below it.
        const engine::Material* material = inherited;
        std::string materialName = inheritedName;
        if (std::shared_ptr<const engine::Material> own = services_.getMaterial(p, "material")) {
            keepAlive_.push_back(own);
            if (!material) {
                material = own.get();
                const engine::Value* value = p.getValue("material");
                materialName = value->isString() ? value->asString() : p.keyPath("material");
            }
        }

        if (p.has("type")) return leaf(p, transform, slot(material, materialName));
        if (p.has("use")) return use(p, transform, material, materialName);
        return operation(p, transform, material, materialName);
    }

    // Reads every named solid that the tree did not use, so that its mistakes and unknown keys
    // are reported too.
    void checkUnused() {
        if (!library_) return;
        for (const auto& [name, value] : library_->value().members()) {
            if (used_.count(name)) continue;
            Solid scratch;
            Reader check(services_, library_, scratch, nullptr);
            check.used_ = used_;
            check.node(library_->getObject(name), Affine{}, nullptr, {});
        }
    }

private:
    std::uint32_t slot(const engine::Material* material, const std::string& name) {
        if (!out_) return 0;
        auto it = slots_.find(material);
        if (it != slots_.end()) return it->second;
        const auto index = static_cast<std::uint32_t>(out_->materials.size());
        std::shared_ptr<const engine::Material> owner;
        for (const auto& kept : keepAlive_)
            if (kept.get() == material) owner = kept;
        out_->materials.push_back(owner);
        out_->materialNames.push_back(material ? name : std::string());
        slots_.emplace(material, index);
        return index;
    }

    std::uint32_t leaf(const Properties& p, const Affine& transform, std::uint32_t materialSlot) {
        const std::string type =
            p.getEnum("type", "", {"sphere", "box", "cylinder", "cone", "torus", "halfspace"});
        const Range positive = Range::positive();
        Primitive primitive;
        Affine placement;
        if (type == "sphere") {
            primitive = Primitive::sphere(p.get<double>("radius", 1.0, positive));
        } else if (type == "box") {
            glm::dvec3 size;
            const engine::Value* value = p.getValue("size");
            if (value && value->isNumber()) size = glm::dvec3(p.getRequired<double>("size", positive));
            else size = readVector(p, "size", glm::vec3(1.0f), positive);
            primitive = Primitive::box(size);
        } else if (type == "cylinder") {
            const double radius = p.get<double>("radius", 1.0, positive);
            primitive = Primitive::cylinder(radius, p.get<double>("height", 1.0, positive));
        } else if (type == "cone") {
            const double bottom = p.get<double>("radius", 1.0, Range::nonNegative());
            const double top = p.get<double>("top_radius", 0.0, Range::nonNegative());
            if (bottom == 0.0 && top == 0.0) throw p.error("radius", "a cone needs a radius > 0 at one end at least");
            primitive = Primitive::cone(bottom, top, p.get<double>("height", 1.0, positive));
        } else if (type == "torus") {
            const double major = p.get<double>("major_radius", 1.0, positive);
            const double minor = p.get<double>("minor_radius", 0.25, positive);
            if (minor >= major)
                throw p.error("minor_radius", "minor_radius must be less than major_radius (" + std::to_string(major) +
                                                  "): a torus without a hole is not supported");
            primitive = Primitive::torus(major, minor);
        } else {
            // n . x <= offset, for the unit normal n.
            const glm::dvec3 normal = readVector(p, "normal", glm::vec3(0.0f, 1.0f, 0.0f));
            if (glm::length(normal) == 0.0) throw p.error("normal", "the normal must not be [0, 0, 0]");
            const glm::dvec3 n = glm::normalize(normal);
            const double offset = p.get<double>("offset", 0.0);
            primitive = Primitive::halfSpace();
            placement = Affine::trs(offset * n, rotationFromY(n), glm::dvec3(1.0));
        }
        return solid_.addLeaf(primitive, transform * placement, materialSlot);
    }

    std::uint32_t use(const Properties& p, const Affine& transform, const engine::Material* material,
                      const std::string& materialName) {
        const std::string name = p.getRequired<std::string>("use");
        std::vector<std::string> names;
        if (library_)
            for (const auto& member : library_->value().members()) names.push_back(member.first);
        if (std::find(names.begin(), names.end(), name) == names.end()) {
            std::string list;
            for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
            throw p.error("use", "unknown solid \"" + name + "\"; the geometry's \"solids\" are: " +
                                     (list.empty() ? "none" : list));
        }
        if (std::find(path_.begin(), path_.end(), name) != path_.end()) {
            std::string cycle;
            for (const std::string& step : path_) cycle += step + " -> ";
            throw p.error("use", "solid \"" + name + "\" uses itself (" + cycle + name + ")");
        }
        used_.insert(name);
        path_.push_back(name);
        const std::uint32_t result = node(library_->getObject(name), transform, material, materialName);
        path_.pop_back();
        return result;
    }

    std::uint32_t operation(const Properties& p, const Affine& transform, const engine::Material* material,
                            const std::string& materialName) {
        const std::string opName = p.getEnum("op", "", {"union", "intersection", "difference"});
        const Operation op = opName == "union"          ? Operation::Union
                             : opName == "intersection" ? Operation::Intersection
                                                        : Operation::Difference;
        if (!p.has("operands")) throw p.error("operands", "required key 'operands' is missing");
        const engine::Value* value = p.getValue("operands");
        if (!value->isArray()) throw p.error("operands", "expected an array of solids");
        const std::vector<Properties> operands = p.getObjectArray("operands");
        if (operands.empty()) throw p.error("operands", "an operation needs at least one operand");
        if (op == Operation::Difference && operands.size() < 2)
            throw p.error("operands", "a difference needs the solid to cut and at least one cutter");
        std::vector<std::uint32_t> nodes;
        for (const Properties& operand : operands) nodes.push_back(node(operand, transform, material, materialName));
        return solid_.addOperation(op, nodes);
    }

    engine::HostServices& services_;
    std::optional<Properties> library_;
    Solid& solid_;
    ParsedSolid* out_;
    std::map<const engine::Material*, std::uint32_t> slots_;
    std::vector<std::shared_ptr<const engine::Material>> keepAlive_;
    std::vector<std::string> path_;
    std::set<std::string> used_;
};

}  // namespace

ParsedSolid readSolid(const Properties& properties, engine::HostServices& services) {
    ParsedSolid result;
    auto solid = std::make_shared<Solid>();
    std::optional<Properties> library = properties.getOptionalObject("solids");
    Reader reader(services, library, *solid, &result);
    const Properties tree = properties.getObject("solid");
    const std::uint32_t root = reader.node(tree, Affine{}, nullptr, {});
    reader.checkUnused();
    try {
        solid->finalize(root);
    } catch (const std::invalid_argument& e) {
        throw properties.error("solid", e.what());
    }
    if (result.materials.empty()) {
        result.materials.push_back(nullptr);
        result.materialNames.emplace_back();
    }
    result.solid = std::move(solid);
    return result;
}

Representation readRepresentation(const Properties& properties) {
    Representation result;
    result.brep = properties.getEnum("representation", "exact", {"exact", "brep"}) == "brep";
    if (!result.brep) return result;
    result.method = properties.getEnum("brep_method", "auto", {"auto", "exact", "level_set"});
    result.resolution = properties.getOptional<int>("brep_resolution", Range{8, 4096});
    result.tolerance = properties.getOptional<double>("brep_tolerance", Range::positive());
    result.adaptivity = properties.getOptional<double>("brep_adaptivity", Range::unit());
    return result;
}

}  // namespace csg

#include "inline_mesh.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace shapes {

namespace {

using engine::Properties;
using engine::Value;

[[noreturn]] void failAt(const Properties& properties, std::string_view key, std::size_t index, const Value& item,
                         const std::string& message) {
    throw engine::SceneError(
        engine::Diagnostic{item.loc(), properties.keyPath(key) + "[" + std::to_string(index) + "]", message});
}

float toFloat(const Properties& properties, std::string_view key, std::size_t index, const Value& item) {
    if (!item.isNumber()) failAt(properties, key, index, item, std::string("expected a number, got ") + item.describe());
    const double x = item.asNumber();
    // Checked before the conversion, which is undefined for values beyond the float range.
    if (!(std::fabs(x) <= double(std::numeric_limits<float>::max()))) {
        failAt(properties, key, index, item, "the number does not fit a float");
    }
    return static_cast<float>(x);
}

// An array of N-tuples written either nested ([[x, y, z], ...]) or flat ([x, y, z, ...]).
template <int N>
std::vector<glm::vec<N, float>> readTuples(const Properties& properties, std::string_view key, bool required) {
    std::vector<glm::vec<N, float>> tuples;
    const Value* value = properties.getValue(key);
    const std::string shape = N == 3 ? "[[x, y, z], ...] or [x, y, z, ...]" : "[[u, v], ...] or [u, v, ...]";
    if (!value) {
        if (required) throw properties.error(key, "the key is required: an array " + shape);
        return tuples;
    }
    if (!value->isArray()) {
        throw properties.error(key, "expected an array " + shape + ", got " + value->describe());
    }
    const std::vector<Value>& items = value->items();
    if (!items.empty() && items.front().isArray()) {
        tuples.reserve(items.size());
        for (std::size_t i = 0; i < items.size(); ++i) {
            const Value& item = items[i];
            if (!item.isArray() || item.items().size() != std::size_t(N)) {
                failAt(properties, key, i, item, "expected an array of " + std::to_string(N) + " numbers");
            }
            glm::vec<N, float> tuple;
            for (int c = 0; c < N; ++c) {
                tuple[c] = toFloat(properties, key, i, item.items()[std::size_t(c)]);
            }
            tuples.push_back(tuple);
        }
    } else {
        if (items.size() % N != 0) {
            throw properties.error(key, "a flat array needs a multiple of " + std::to_string(N) + " numbers, got " +
                                            std::to_string(items.size()));
        }
        tuples.reserve(items.size() / N);
        for (std::size_t i = 0; i < items.size(); i += N) {
            glm::vec<N, float> tuple;
            for (int c = 0; c < N; ++c) tuple[c] = toFloat(properties, key, i + std::size_t(c), items[i + std::size_t(c)]);
            tuples.push_back(tuple);
        }
    }
    return tuples;
}

std::vector<std::uint32_t> readIndices(const Properties& properties) {
    const Value* value = properties.getValue("indices");
    if (!value) throw properties.error("indices", "the key is required: an array of vertex indices, 3 per triangle");
    if (!value->isArray()) throw properties.error("indices", std::string("expected an array, got ") + value->describe());
    std::vector<std::uint32_t> indices;
    indices.reserve(value->items().size());
    for (std::size_t i = 0; i < value->items().size(); ++i) {
        const Value& item = value->items()[i];
        if (!item.isNumber()) failAt(properties, "indices", i, item, std::string("expected an index, got ") + item.describe());
        const double x = item.asNumber();
        if (x < 0.0 || x != std::floor(x) || x > double(UINT32_MAX)) {
            failAt(properties, "indices", i, item, "expected a whole number from 0 to 4294967295");
        }
        indices.push_back(static_cast<std::uint32_t>(x));
    }
    return indices;
}

// validateMesh() on the mesh as far as it has been read, so that its message is located at
// the key that was added last.
void validateUpTo(const engine::TriangleMesh& mesh, const Properties& properties, std::string_view key) {
    try {
        engine::validateMesh(mesh, "the mesh");
    } catch (const engine::Error& e) {
        throw properties.error(key, e.what());
    }
}

}  // namespace

engine::TriangleMesh readInlineMesh(const Properties& properties) {
    engine::TriangleMesh mesh;
    mesh.positions = readTuples<3>(properties, "positions", true);
    mesh.indices = readIndices(properties);
    validateUpTo(mesh, properties, "indices");

    mesh.normals = readTuples<3>(properties, "normals", false);
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        const float length = glm::length(mesh.normals[i]);
        if (!(length > 0.0f) || !std::isfinite(length)) {
            throw properties.error("normals", "normal " + std::to_string(i) + " has no direction");
        }
        mesh.normals[i] /= length;
    }
    validateUpTo(mesh, properties, "normals");

    mesh.uvs = readTuples<2>(properties, "uvs", false);
    validateUpTo(mesh, properties, "uvs");
    return mesh;
}

}  // namespace shapes

#include <spatial/polygon_bsp.h>

#include <engine/error.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>

namespace spatial {

namespace {

struct Plane {
    glm::vec3 normal;
    float offset;
    float distance(const glm::vec3& p) const { return glm::dot(normal, p) - offset; }
};

// Newell's method: the normal of a planar polygon, robust to collinear runs of vertices.
// Zero for a polygon of zero area.
glm::vec3 newellNormal(const std::vector<glm::vec3>& vertices) {
    glm::vec3 normal(0.0f);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const glm::vec3& a = vertices[i];
        const glm::vec3& b = vertices[(i + 1) % vertices.size()];
        normal += glm::vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return normal;
}

Plane planeOf(const BspPolygon& polygon) {
    const glm::vec3 normal = glm::normalize(newellNormal(polygon.vertices));
    glm::vec3 centroid(0.0f);
    for (const glm::vec3& v : polygon.vertices) centroid += v;
    centroid /= float(polygon.vertices.size());
    return {normal, glm::dot(normal, centroid)};
}

enum class Side { Coplanar, Front, Back, Spanning };

int vertexSide(const Plane& plane, const glm::vec3& v, float tolerance) {
    const float d = plane.distance(v);
    return d > tolerance ? 1 : d < -tolerance ? -1 : 0;
}

Side classify(const Plane& plane, const BspPolygon& polygon, float tolerance) {
    bool front = false, back = false;
    for (const glm::vec3& v : polygon.vertices) {
        const int side = vertexSide(plane, v, tolerance);
        front |= side > 0;
        back |= side < 0;
    }
    return front && back ? Side::Spanning : front ? Side::Front : back ? Side::Back : Side::Coplanar;
}

// Cuts a convex polygon by the plane; vertices on the plane go to both pieces.
void split(const Plane& plane, const BspPolygon& polygon, float tolerance, BspPolygon& front, BspPolygon& back) {
    front = {{}, polygon.id};
    back = {{}, polygon.id};
    const std::size_t n = polygon.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3& a = polygon.vertices[i];
        const glm::vec3& b = polygon.vertices[(i + 1) % n];
        const int sideA = vertexSide(plane, a, tolerance), sideB = vertexSide(plane, b, tolerance);
        if (sideA >= 0) front.vertices.push_back(a);
        if (sideA <= 0) back.vertices.push_back(a);
        if (sideA * sideB < 0) {
            const float da = plane.distance(a), db = plane.distance(b);
            const glm::vec3 crossing = a + (b - a) * (da / (da - db));
            front.vertices.push_back(crossing);
            back.vertices.push_back(crossing);
        }
    }
}

bool hasArea(const BspPolygon& polygon) {
    return polygon.vertices.size() >= 3 && glm::dot(newellNormal(polygon.vertices), newellNormal(polygon.vertices)) > 0.0f;
}

}  // namespace

void PolygonBsp::build(std::span<const BspPolygon> polygons, const PolygonBspParameters& parameters) {
    if (parameters.candidates < 1) throw engine::Error("spatial::PolygonBsp: candidates must be at least 1");
    if (!(parameters.splitWeight >= 0.0f) || !std::isfinite(parameters.splitWeight))
        throw engine::Error("spatial::PolygonBsp: splitWeight must be a finite number >= 0");
    if (!(parameters.planeTolerance >= 0.0f && parameters.planeTolerance < 0.1f))
        throw engine::Error("spatial::PolygonBsp: planeTolerance must be in [0, 0.1)");
    engine::Bounds3 bounds;
    std::vector<BspPolygon> input;
    for (std::size_t i = 0; i < polygons.size(); ++i) {
        const BspPolygon& polygon = polygons[i];
        if (polygon.vertices.size() < 3)
            throw engine::Error("spatial::PolygonBsp: polygon " + std::to_string(i) + " has " + std::to_string(polygon.vertices.size()) +
                                " vertices (at least 3)");
        for (const glm::vec3& v : polygon.vertices) {
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                throw engine::Error("spatial::PolygonBsp: polygon " + std::to_string(i) + " has a vertex that is not finite");
            bounds.extend(v);
        }
        if (hasArea(polygon)) input.push_back(polygon);
    }
    fragments_.clear();
    nodes_.clear();
    if (input.empty()) return;
    const glm::vec3 extent = bounds.extent();
    const float tolerance = parameters.planeTolerance * std::max({extent.x, extent.y, extent.z, 1e-30f});
    buildNode(std::move(input), parameters, tolerance);
}

// Iterative, so that a degenerate input (every plane parallel, one per level) cannot overflow
// the stack.
void PolygonBsp::buildNode(std::vector<BspPolygon> polygons, const PolygonBspParameters& parameters, float tolerance) {
    struct Task {
        std::vector<BspPolygon> polygons;
        std::int32_t parent;
        bool front;
    };
    std::vector<Task> tasks;
    tasks.push_back({std::move(polygons), -1, false});
    while (!tasks.empty()) {
        Task task = std::move(tasks.back());
        tasks.pop_back();
        std::vector<BspPolygon>& list = task.polygons;

        // The splitter: the cheapest of a few evenly spaced candidates (deterministic).
        const std::size_t candidates = std::min(list.size(), std::size_t(parameters.candidates));
        std::size_t best = 0;
        float bestCost = std::numeric_limits<float>::infinity();
        for (std::size_t c = 0; c < candidates; ++c) {
            const std::size_t index = c * list.size() / candidates;
            const Plane plane = planeOf(list[index]);
            int splits = 0, front = 0, back = 0;
            for (const BspPolygon& polygon : list) {
                switch (classify(plane, polygon, tolerance)) {
                    case Side::Spanning: ++splits; break;
                    case Side::Front: ++front; break;
                    case Side::Back: ++back; break;
                    case Side::Coplanar: break;
                }
            }
            const float cost = float(splits) * parameters.splitWeight + float(std::abs(front - back));
            if (cost < bestCost) {
                bestCost = cost;
                best = index;
            }
        }
        const Plane plane = planeOf(list[best]);

        std::vector<BspPolygon> frontList, backList;
        const auto firstFragment = std::uint32_t(fragments_.size());
        for (BspPolygon& polygon : list) {
            switch (classify(plane, polygon, tolerance)) {
                case Side::Coplanar: fragments_.push_back(std::move(polygon)); break;
                case Side::Front: frontList.push_back(std::move(polygon)); break;
                case Side::Back: backList.push_back(std::move(polygon)); break;
                case Side::Spanning: {
                    BspPolygon front, back;
                    split(plane, polygon, tolerance, front, back);
                    if (hasArea(front)) frontList.push_back(std::move(front));
                    if (hasArea(back)) backList.push_back(std::move(back));
                    break;
                }
            }
        }
        const auto node = std::int32_t(nodes_.size());
        nodes_.push_back({plane.normal, plane.offset, firstFragment, std::uint32_t(fragments_.size()) - firstFragment});
        if (task.parent >= 0) (task.front ? nodes_[std::size_t(task.parent)].front : nodes_[std::size_t(task.parent)].back) = node;
        if (!backList.empty()) tasks.push_back({std::move(backList), node, false});
        if (!frontList.empty()) tasks.push_back({std::move(frontList), node, true});
    }
}

std::vector<std::uint32_t> PolygonBsp::backToFront(const glm::vec3& eye) const {
    std::vector<std::uint32_t> order;
    order.reserve(fragments_.size());
    if (nodes_.empty()) return order;
    // Entries: a node to expand (its index), or its own pieces to emit (~index).
    std::vector<std::int32_t> stack{0};
    while (!stack.empty()) {
        const std::int32_t entry = stack.back();
        stack.pop_back();
        if (entry < 0) {
            const Node& node = nodes_[std::size_t(~entry)];
            for (std::uint32_t i = 0; i < node.fragmentCount; ++i) order.push_back(node.firstFragment + i);
            continue;
        }
        const Node& node = nodes_[std::size_t(entry)];
        const bool eyeInFront = glm::dot(node.normal, eye) - node.offset >= 0.0f;
        const std::int32_t nearChild = eyeInFront ? node.front : node.back;
        const std::int32_t farChild = eyeInFront ? node.back : node.front;
        // Last pushed, first drawn: the far side, then the plane's pieces, then the near side.
        if (nearChild >= 0) stack.push_back(nearChild);
        stack.push_back(~entry);
        if (farChild >= 0) stack.push_back(farChild);
    }
    return order;
}

}  // namespace spatial

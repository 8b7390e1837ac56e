#include "heightfield_shape.h"

#include <algorithm>
#include <cmath>

namespace terrain {

HeightFieldShape::HeightFieldShape(Surface surface)
    : surface_(std::move(surface)), lod_(surface_), tileCells_(std::min(kTileCells, surface_.cells())),
      tiles_(surface_.cells() / tileCells_) {
    const HeightGrid& grid = surface_.grid();
    tileLow_.resize(std::size_t(tiles_) * std::size_t(tiles_));
    tileHigh_.resize(tileLow_.size());
    for (int ty = 0; ty < tiles_; ++ty) {
        for (int tx = 0; tx < tiles_; ++tx) {
            float low = engine::kInfinity, high = -engine::kInfinity;
            for (int y = ty * tileCells_; y <= (ty + 1) * tileCells_; ++y)
                for (int x = tx * tileCells_; x <= (tx + 1) * tileCells_; ++x) low = std::min(low, grid.at(x, y)), high = std::max(high, grid.at(x, y));
            tileLow_[std::size_t(ty) * std::size_t(tiles_) + std::size_t(tx)] = low;
            tileHigh_[std::size_t(ty) * std::size_t(tiles_) + std::size_t(tx)] = high;
            bounds_.extend(primitiveBounds(std::uint32_t(ty * tiles_ + tx)));
        }
    }
}

engine::Bounds3 HeightFieldShape::primitiveBounds(std::uint32_t primitive) const {
    const int tx = int(primitive) % tiles_, ty = int(primitive) / tiles_;
    const glm::vec3 a = surface_.position(tx * tileCells_, ty * tileCells_);
    const glm::vec3 b = surface_.position((tx + 1) * tileCells_, (ty + 1) * tileCells_);
    engine::Bounds3 box;
    box.extend(glm::vec3(a.x, tileLow_[primitive], a.z));
    box.extend(glm::vec3(b.x, tileHigh_[primitive], b.z));
    return box;
}

namespace {

// Möller-Trumbore in double. Returns t (or a negative value for a miss) and the barycentric
// weights of b and c.
double intersectTriangle(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& a,
                         const glm::dvec3& b, const glm::dvec3& c, double& u, double& v) {
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(direction, e2);
    const double det = glm::dot(e1, p);
    if (det == 0.0) return -1.0;
    const double inv = 1.0 / det;
    const glm::dvec3 s = origin - a;
    u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) return -1.0;
    const glm::dvec3 q = glm::cross(s, e1);
    v = glm::dot(direction, q) * inv;
    if (v < 0.0 || u + v > 1.0) return -1.0;
    return glm::dot(e2, q) * inv;
}

}  // namespace

bool HeightFieldShape::trace(const engine::Ray& ray, std::uint32_t primitive, engine::ShapeHit* hit) const {
    const engine::Bounds3 box = primitiveBounds(primitive);
    const glm::dvec3 origin(ray.origin), direction(ray.direction);
    // Clip the ray to the tile's box.
    double t0 = ray.tMin, t1 = ray.tMax;
    for (int axis = 0; axis < 3; ++axis) {
        const double inv = 1.0 / direction[axis];
        double near = (double(box.lower[axis]) - origin[axis]) * inv, far = (double(box.upper[axis]) - origin[axis]) * inv;
        if (near > far) std::swap(near, far);
        if (std::isnan(near)) near = -INFINITY;  // parallel ray on the slab's plane
        if (std::isnan(far)) far = INFINITY;
        t0 = std::max(t0, near);
        t1 = std::min(t1, far);
        if (t0 > t1) return false;
    }

    // Walk the cells the ray crosses inside the tile, in grid coordinates.
    const int tx = int(primitive) % tiles_, ty = int(primitive) / tiles_;
    const int cx0 = tx * tileCells_, cy0 = ty * tileCells_, cx1 = cx0 + tileCells_ - 1, cy1 = cy0 + tileCells_ - 1;
    const double toGrid = 1.0 / surface_.spacing(), origin0 = -0.5 * double(surface_.extent());
    const double gx = (origin.x - origin0) * toGrid, gy = (origin.z - origin0) * toGrid;
    const double dgx = direction.x * toGrid, dgy = direction.z * toGrid;
    const double tStart = t0;
    int cx = std::clamp(int(std::floor(gx + dgx * tStart)), cx0, cx1);
    int cy = std::clamp(int(std::floor(gy + dgy * tStart)), cy0, cy1);
    const int stepX = dgx > 0.0 ? 1 : -1, stepY = dgy > 0.0 ? 1 : -1;
    const double tDeltaX = dgx != 0.0 ? std::fabs(1.0 / dgx) : INFINITY;
    const double tDeltaY = dgy != 0.0 ? std::fabs(1.0 / dgy) : INFINITY;
    double tNextX = dgx != 0.0 ? ((cx + (stepX > 0 ? 1 : 0)) - gx) / dgx : INFINITY;
    double tNextY = dgy != 0.0 ? ((cy + (stepY > 0 ? 1 : 0)) - gy) / dgy : INFINITY;

    const HeightGrid& grid = surface_.grid();
    double tCellStart = t0;
    for (;;) {
        const double tCellEnd = std::min({tNextX, tNextY, t1});
        // Skip cells whose heights the ray passes above or below.
        const float h00 = grid.at(cx, cy), h10 = grid.at(cx + 1, cy), h01 = grid.at(cx, cy + 1), h11 = grid.at(cx + 1, cy + 1);
        const double low = std::min({h00, h10, h01, h11}), high = std::max({h00, h10, h01, h11});
        const double y0 = origin.y + direction.y * tCellStart, y1 = origin.y + direction.y * tCellEnd;
        const double margin = 1e-6 * (std::fabs(low) + std::fabs(high) + 1.0);
        if (std::max(y0, y1) >= low - margin && std::min(y0, y1) <= high + margin) {
            const glm::dvec3 a(surface_.position(cx, cy)), b(surface_.position(cx + 1, cy));
            const glm::dvec3 c(surface_.position(cx, cy + 1)), d(surface_.position(cx + 1, cy + 1));
            // The Surface's split: (a, c, d) and (a, d, b).
            double bestT = INFINITY, bestU = 0.0, bestV = 0.0;
            bool second = false;
            for (int k = 0; k < 2; ++k) {
                double u, v;
                const double t = k == 0 ? intersectTriangle(origin, direction, a, c, d, u, v)
                                        : intersectTriangle(origin, direction, a, d, b, u, v);
                const float tf = float(t);
                if (tf > ray.tMin && tf < ray.tMax && t < bestT) bestT = t, bestU = u, bestV = v, second = k == 1;
            }
            if (bestT < INFINITY) {
                if (!hit) return true;
                // Second and third corners of the triangle hit: (c, d) or (d, b).
                const int i1x = second ? cx + 1 : cx, i1y = cy + 1;
                const int i2x = cx + 1, i2y = second ? cy : cy + 1;
                const glm::dvec3 p0(surface_.position(cx, cy)), p1(surface_.position(i1x, i1y)), p2(surface_.position(i2x, i2y));
                hit->t = float(bestT);
                hit->geometricNormal = glm::vec3(glm::cross(p1 - p0, p2 - p0));
                const double w0 = 1.0 - bestU - bestV;
                const glm::vec3 n = float(w0) * surface_.normal(cx, cy) + float(bestU) * surface_.normal(i1x, i1y) +
                                    float(bestV) * surface_.normal(i2x, i2y);
                hit->shadingNormal = glm::normalize(n);
                hit->uv = float(w0) * surface_.uv(cx, cy) + float(bestU) * surface_.uv(i1x, i1y) + float(bestV) * surface_.uv(i2x, i2y);
                hit->materialSlot = 0;
                return true;
            }
        }
        if (tCellEnd >= t1) return false;
        tCellStart = tCellEnd;
        if (tNextX < tNextY) {
            cx += stepX;
            tNextX += tDeltaX;
            if (cx < cx0 || cx > cx1) return false;
        } else {
            cy += stepY;
            tNextY += tDeltaY;
            if (cy < cy0 || cy > cy1) return false;
        }
    }
}

bool HeightFieldShape::intersect(const engine::Ray& ray, std::uint32_t primitive, engine::ShapeHit& hit) const {
    return trace(ray, primitive, &hit);
}

bool HeightFieldShape::occluded(const engine::Ray& ray, std::uint32_t primitive) const { return trace(ray, primitive, nullptr); }

engine::TriangleMesh HeightFieldShape::tessellate(float tolerance) const {
    // The LOD patches within the tolerance; a tolerance too small (or invalid) for the cap
    // takes the smallest node error that keeps the mesh under kMaxTessellatedTriangles.
    float allowed = tolerance > 0.0f ? tolerance : 0.0f;
    for (;;) {
        const std::vector<Patch> patches = lod_.selectByError(allowed);
        const std::size_t triangles = patches.size() * std::size_t(lod_.patchCells()) * std::size_t(lod_.patchCells()) * 2;
        if (triangles <= kMaxTessellatedTriangles || allowed >= lod_.nodeError(0, 0, 0)) return lod_.mesh(patches);
        allowed = std::max(2.0f * allowed, 1e-3f * lod_.nodeError(0, 0, 0));
    }
}

engine::ViewPieces HeightFieldShape::viewTessellation(const engine::ShapeView& view) const {
    const std::vector<Patch> patches = lod_.select(view);
    const std::lock_guard<std::mutex> lock(viewMutex_);
    const std::uint64_t call = ++viewCalls_;
    engine::ViewPieces pieces;
    pieces.reserve(patches.size());
    for (const Patch& p : patches) {
        const std::uint64_t key = (std::uint64_t(p.level) << 56) | (std::uint64_t(p.stitch) << 48) | (std::uint64_t(p.y) << 24) | std::uint64_t(p.x);
        CachedPatch& cached = patchCache_[key];
        if (!cached.mesh) cached.mesh = std::make_shared<const engine::TriangleMesh>(lod_.patchMesh(p));
        cached.lastUsed = call;
        pieces.push_back(cached.mesh);
    }
    // Keep dropped patches for when the view comes back: as many as are in use, and 1,024
    // more; the least recently used go first.
    const std::size_t keep = 2 * patches.size() + kMinCachedPatches;
    if (patchCache_.size() > keep) {
        std::vector<std::pair<std::uint64_t, std::uint64_t>> byAge;  // (last used, key)
        for (const auto& [key, cached] : patchCache_)
            if (cached.lastUsed != call) byAge.emplace_back(cached.lastUsed, key);
        std::sort(byAge.begin(), byAge.end());
        for (std::size_t k = 0; k < byAge.size() && patchCache_.size() > keep; ++k) patchCache_.erase(byAge[k].second);
    }
    return pieces;
}

}  // namespace terrain

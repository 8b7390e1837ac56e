#pragma once

// A height grid placed in space: the x-z square [-extent/2, extent/2]^2 centred on the
// origin, heights along +y. Every representation (full mesh, ray-marched height field, LOD
// patches) takes its vertices, normals, uvs and cell triangulation from here, so they all
// describe exactly the same surface.

#include <terrain/heightfield.h>

#include <engine/geometry.h>

#include <memory>

namespace terrain {

class Surface {
public:
    Surface(std::shared_ptr<const HeightGrid> grid, float extent, bool wrap);

    const HeightGrid& grid() const { return *grid_; }
    int cells() const { return grid_->size - 1; }  // cells a side
    float extent() const { return extent_; }
    float spacing() const { return spacing_; }
    bool wraps() const { return wrap_; }

    glm::vec3 position(int x, int y) const {
        return {origin_ + float(x) * spacing_, grid_->at(x, y), origin_ + float(y) * spacing_};
    }
    // Unit normal from central differences of the heights (one-sided at a border, wrapped
    // around when the terrain tiles, so tiles join without a shading seam).
    glm::vec3 normal(int x, int y) const;
    glm::vec2 uv(int x, int y) const { return {float(x) / float(cells()), 1.0f - float(y) / float(cells())}; }

    // Cell (x, y) spans grid points x..x+1, y..y+1 and is split along the diagonal from
    // (x, y) to (x + 1, y + 1) into two triangles, counter-clockwise seen from above:
    // (x,y) (x,y+1) (x+1,y+1) and (x,y) (x+1,y+1) (x+1,y).

    // The whole grid as one mesh with smooth normals and uvs.
    engine::TriangleMesh fullMesh() const;

    // Height of the triangulated surface at grid coordinates (gx, gy) in [0, cells()].
    float interpolatedHeight(double gx, double gy) const;

private:
    std::shared_ptr<const HeightGrid> grid_;
    float extent_;
    float spacing_;
    float origin_;
    bool wrap_;
};

}  // namespace terrain

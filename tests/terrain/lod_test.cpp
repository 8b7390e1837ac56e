// The LOD quadtree: patch triangulations in every stitching configuration tile their square;
// selected patches are balanced, watertight (every inner edge shared by exactly two
// triangles, so neighbours of different levels have identical vertices on their shared side)
// and within their error bound of every height of the grid.

#include "heightfield_shape.h"
#include "lod.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <tuple>

namespace {

using terrain::Patch;
using terrain::TerrainLod;

// A smooth terrain (H = 1.6), whose errors fall quickly enough with the level for views and
// tolerances to select several levels.
// A 1920x1080 perspective view with a vertical field of view of 0.8 radians, from `eye`.
engine::ShapeView cameraView(const glm::vec3& eye, float pixelError) {
    engine::ShapeView view;
    view.eye = eye;
    view.pixelsPerUnit = 1080.0f / (2.0f * std::tan(0.5f * 0.8f));
    view.pixelError = pixelError;
    return view;
}

terrain::Surface makeSurface(int exponent, std::uint64_t seed = 4) {
    terrain::FractalParams p;
    p.exponent = exponent;
    p.H = 1.6;
    p.d = 20.0;
    p.seed = seed;
    p.threads = 1;
    return terrain::Surface(std::make_shared<terrain::HeightGrid>(terrain::generate(p)), 256.0f, false);
}

TEST(TerrainLod, EveryStitchingTilesThePatchWithUpwardTriangles) {
    const terrain::Surface surface = makeSurface(7);
    const TerrainLod lod(surface);
    const int n = lod.patchCells();
    for (int mask = 0; mask < 16; ++mask) {
        long long doubledArea = 0;
        for (const TerrainLod::LocalTriangle& t : lod.patchTriangles(std::uint8_t(mask))) {
            const long long area = (long long)(t.i[1] - t.i[0]) * (t.j[2] - t.j[0]) - (long long)(t.i[2] - t.i[0]) * (t.j[1] - t.j[0]);
            // Counter-clockwise seen from above (+y) with i along x and j along z gives a
            // negative value of this cross product: the Surface's (0,0) (0,1) (1,1) gives -1.
            ASSERT_LT(area, 0) << "mask " << mask << ": degenerate or flipped triangle";
            doubledArea -= area;
            // Stitched sides keep only even vertices.
            for (int c = 0; c < 3; ++c) {
                if ((mask & terrain::kLowY) && t.j[c] == 0) {
                    ASSERT_EQ(t.i[c] % 2, 0);
                }
                if ((mask & terrain::kHighY) && t.j[c] == n) {
                    ASSERT_EQ(t.i[c] % 2, 0);
                }
                if ((mask & terrain::kLowX) && t.i[c] == 0) {
                    ASSERT_EQ(t.j[c] % 2, 0);
                }
                if ((mask & terrain::kHighX) && t.i[c] == n) {
                    ASSERT_EQ(t.j[c] % 2, 0);
                }
            }
        }
        // No overlaps and no holes: the areas add up to the square (all are positive).
        EXPECT_EQ(doubledArea, 2ll * n * n) << "mask " << mask;
    }
}

// Identity of a vertex: its exact position bits (patches compute positions of the same grid
// point with the same function, so equal points are bitwise equal).
using VertexKey = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;
VertexKey key(const glm::vec3& p) {
    std::uint32_t b[3];
    std::memcpy(b, &p, sizeof b);
    return {b[0], b[1], b[2]};
}

// Every edge of the mesh is used by two triangles in opposite directions, except edges on the
// terrain's outer border, used once.
void expectWatertight(const engine::TriangleMesh& mesh, float halfExtent) {
    std::map<std::pair<VertexKey, VertexKey>, int> directed;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        for (int c = 0; c < 3; ++c) {
            const glm::vec3 a = mesh.positions[mesh.indices[3 * t + std::size_t(c)]];
            const glm::vec3 b = mesh.positions[mesh.indices[3 * t + std::size_t((c + 1) % 3)]];
            ++directed[{key(a), key(b)}];
        }
    }
    int border = 0, inner = 0;
    for (const auto& [edge, count] : directed) {
        ASSERT_EQ(count, 1) << "an edge used twice in the same direction (overlap)";
        if (directed.count({edge.second, edge.first})) {
            ++inner;
            continue;
        }
        // An unmatched edge must lie on the terrain's border; anywhere else it is a crack or a
        // T-junction.
        float a[3], b[3];
        const auto [ax, ay, az] = edge.first;
        const auto [bx, by, bz] = edge.second;
        std::memcpy(&a[0], &ax, 4), std::memcpy(&a[2], &az, 4), std::memcpy(&b[0], &bx, 4), std::memcpy(&b[2], &bz, 4);
        (void)ay, (void)by;
        const bool onBorder = (a[0] == b[0] && std::fabs(a[0]) == halfExtent) || (a[2] == b[2] && std::fabs(a[2]) == halfExtent);
        ASSERT_TRUE(onBorder) << "open edge inside the terrain at (" << a[0] << ", " << a[2] << ") - (" << b[0] << ", " << b[2] << ")";
        ++border;
    }
    EXPECT_GT(inner, 0);
    EXPECT_GT(border, 0);
}

// Height of the mesh's triangle covering each grid point, compared with the grid.
double largestDeviation(const engine::TriangleMesh& mesh, const terrain::Surface& surface, std::size_t& covered) {
    const int size = surface.grid().size;
    std::vector<char> seen(std::size_t(size) * std::size_t(size), 0);
    double worst = 0.0;
    const double toGrid = 1.0 / surface.spacing(), origin = -0.5 * surface.extent();
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        double gx[3], gy[3], h[3];
        for (int c = 0; c < 3; ++c) {
            const glm::vec3 p = mesh.positions[mesh.indices[3 * t + std::size_t(c)]];
            gx[c] = std::round((p.x - origin) * toGrid), gy[c] = std::round((p.z - origin) * toGrid), h[c] = p.y;
        }
        const double area = (gx[1] - gx[0]) * (gy[2] - gy[0]) - (gx[2] - gx[0]) * (gy[1] - gy[0]);
        for (int y = int(std::min({gy[0], gy[1], gy[2]})); y <= int(std::max({gy[0], gy[1], gy[2]})); ++y) {
            for (int x = int(std::min({gx[0], gx[1], gx[2]})); x <= int(std::max({gx[0], gx[1], gx[2]})); ++x) {
                const double w0 = ((gx[1] - x) * (gy[2] - y) - (gx[2] - x) * (gy[1] - y)) / area;
                const double w1 = ((gx[2] - x) * (gy[0] - y) - (gx[0] - x) * (gy[2] - y)) / area;
                const double w2 = 1.0 - w0 - w1;
                if (w0 < -1e-12 || w1 < -1e-12 || w2 < -1e-12) continue;
                seen[std::size_t(y) * std::size_t(size) + std::size_t(x)] = 1;
                worst = std::max(worst, std::fabs(surface.grid().at(x, y) - (w0 * h[0] + w1 * h[1] + w2 * h[2])));
            }
        }
    }
    covered = std::size_t(std::count(seen.begin(), seen.end(), 1));
    return worst;
}

TEST(TerrainLod, CameraSelectionIsBalancedWatertightAndMeetsThePixelError) {
    const terrain::Surface surface = makeSurface(9);  // 513^2: depth 4
    const TerrainLod lod(surface);
    ASSERT_EQ(lod.depth(), 4);
    // Above one corner: fine there, coarse far away.
    const engine::ShapeView view = cameraView(glm::vec3(-120.0f, 30.0f, -120.0f), 8.0f);
    const std::vector<Patch> patches = lod.select(view);

    int finest = 0, coarsest = lod.depth(), stitched = 0;
    for (const Patch& p : patches) {
        finest = std::max(finest, p.level);
        coarsest = std::min(coarsest, p.level);
        stitched += p.stitch != 0;
        // A patch is coarse only where its error is small enough on screen.
        if (p.level < lod.depth()) {
            EXPECT_LE(lod.screenError(p.level, p.x, p.y, view), view.pixelError);
        }
    }
    EXPECT_GE(finest - coarsest, 2) << "the view should need several levels";
    EXPECT_GT(stitched, 0);
    expectWatertight(lod.mesh(patches), 128.0f);
    // Each patch, as stitched, stays within its error of the heights it covers.
    for (const Patch& p : patches) {
        std::size_t covered = 0;
        EXPECT_LE(largestDeviation(lod.patchMesh(p), surface, covered), lod.nodeError(p.level, p.x, p.y) + 1e-4)
            << "patch " << p.level << " " << p.x << " " << p.y << " stitch " << int(p.stitch);
    }

    // The patch under the eye is finer than the one in the far corner.
    auto levelAt = [&](float x, float z) {
        for (const Patch& p : patches) {
            const engine::Bounds3 b = lod.nodeBounds(p.level, p.x, p.y);
            if (x >= b.lower.x && x <= b.upper.x && z >= b.lower.z && z <= b.upper.z) return p.level;
        }
        return -1;
    };
    EXPECT_GT(levelAt(-120.0f, -120.0f), levelAt(120.0f, 120.0f));
}

TEST(TerrainLod, ToleranceSelectionStaysWithinTheErrorBound) {
    const terrain::Surface surface = makeSurface(8);  // 257^2: depth 3
    const TerrainLod lod(surface);
    std::size_t previousTriangles = 0;
    // Tolerances that stop the selection at each level in turn: the largest error of the level.
    std::vector<float> tolerances;
    for (int level = 0; level < lod.depth(); ++level) {
        float largest = 0.0f;
        for (int y = 0; y < (1 << level); ++y)
            for (int x = 0; x < (1 << level); ++x) largest = std::max(largest, lod.nodeError(level, x, y));
        // Half of it selects a mix of levels (and so stitching) as well.
        tolerances.push_back(largest);
        tolerances.push_back(0.5f * largest);
    }
    tolerances.push_back(0.0f);
    std::sort(tolerances.begin(), tolerances.end(), std::greater<>());
    for (const float tolerance : tolerances) {
        const std::vector<Patch> patches = lod.selectByError(tolerance);
        const engine::TriangleMesh mesh = lod.mesh(patches);
        std::size_t covered = 0;
        const double deviation = largestDeviation(mesh, surface, covered);
        EXPECT_EQ(covered, std::size_t(257 * 257)) << "tolerance " << tolerance;
        EXPECT_LE(deviation, tolerance + 1e-4) << "tolerance " << tolerance;
        // Only full-resolution leaves may exceed the tolerance (their bound covers stitching
        // they need not have); the measured deviation above holds regardless.
        for (const Patch& p : patches)
            if (p.level < lod.depth()) {
                EXPECT_LE(lod.nodeError(p.level, p.x, p.y), tolerance);
            }
        EXPECT_GE(mesh.triangleCount(), previousTriangles) << "a smaller tolerance needs no fewer triangles";
        previousTriangles = mesh.triangleCount();
        expectWatertight(mesh, 128.0f);
    }
}

TEST(TerrainLod, ErrorsGrowTowardsTheRoot) {
    const terrain::Surface surface = makeSurface(8);
    const TerrainLod lod(surface);
    EXPECT_GT(lod.nodeError(0, 0, 0), 0.0f);
    for (int level = 0; level < lod.depth(); ++level)
        for (int y = 0; y < (1 << level); ++y)
            for (int x = 0; x < (1 << level); ++x)
                for (int c = 0; c < 4; ++c)
                    EXPECT_GE(lod.nodeError(level, x, y), lod.nodeError(level + 1, 2 * x + (c & 1), 2 * y + (c >> 1)));
}

// Nodes outside the view's frustum are not refined: the selection inside it is the same as
// without a frustum, and it has fewer patches.
TEST(TerrainLod, NodesOutsideTheFrustumStayCoarse) {
    const terrain::Surface surface = makeSurface(9);
    const TerrainLod lod(surface);
    engine::ShapeView view = cameraView(glm::vec3(-120.0f, 30.0f, -120.0f), 4.0f);
    const std::vector<Patch> everywhere = lod.select(view);
    // Looking along +x from the corner with a 60 degree field of view: about a sixth of the terrain.
    const glm::mat4 clipFromLocal = glm::perspective(glm::radians(60.0f), 1.0f, 1.0f, 1000.0f) *
                                    glm::lookAt(view.eye, view.eye + glm::vec3(1.0f, -0.3f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    view.clipFromLocal = clipFromLocal;
    const std::vector<Patch> framed = lod.select(view);
    EXPECT_LT(framed.size(), everywhere.size());
    // Outside, only balancing refines (a patch differs from its neighbours by one level at most).
    const auto outside = [&](const Patch& p) { return engine::outsideClipVolume(lod.nodeBounds(p.level, p.x, p.y), clipFromLocal); };
    const auto finestOutside = [&](const std::vector<Patch>& patches) {
        return std::count_if(patches.begin(), patches.end(), [&](const Patch& p) { return p.level == lod.depth() && outside(p); });
    };
    EXPECT_LT(2 * finestOutside(framed), finestOutside(everywhere));
    int inside = 0;
    for (const Patch& p : framed) {
        if (outside(p)) continue;
        ++inside;
        if (p.level < lod.depth()) {
            EXPECT_LE(lod.screenError(p.level, p.x, p.y, view), view.pixelError) << "inside the frustum the error is met";
        }
    }
    EXPECT_GT(inside, 4);
    expectWatertight(lod.mesh(framed), 128.0f);
}

// A triangle budget caps the selection (balancing may add a few patches) and spends it where
// the screen-space error is largest: a larger budget leaves a smaller worst error.
TEST(TerrainLod, TriangleBudgetCapsTheSelectionWorstErrorFirst) {
    const terrain::Surface surface = makeSurface(9);
    const TerrainLod lod(surface);
    engine::ShapeView view = cameraView(glm::vec3(-120.0f, 30.0f, -120.0f), 0.5f);
    const std::size_t unlimited = lod.select(view).size() * lod.patchTriangleCount();
    float previousWorst = engine::kInfinity;
    for (const std::size_t budget : {unlimited / 8, unlimited / 4, unlimited / 2}) {
        view.triangleBudget = budget;
        const std::vector<Patch> patches = lod.select(view);
        EXPECT_LE(patches.size() * lod.patchTriangleCount(), budget + budget / 5) << "budget " << budget;
        EXPECT_GE(patches.size() * lod.patchTriangleCount(), budget / 2) << "budget " << budget;
        float worst = 0.0f;
        for (const Patch& p : patches)
            if (p.level < lod.depth()) worst = std::max(worst, lod.screenError(p.level, p.x, p.y, view));
        EXPECT_GT(worst, view.pixelError) << "the budget, not the pixel error, stopped the refinement";
        EXPECT_LT(worst, previousWorst) << "budget " << budget;
        previousWorst = worst;
        expectWatertight(lod.mesh(patches), 128.0f);
    }
}

engine::TriangleMesh joined(const engine::ViewPieces& pieces) {
    engine::TriangleMesh all;
    for (const auto& piece : pieces) {
        const auto base = std::uint32_t(all.positions.size());
        all.positions.insert(all.positions.end(), piece->positions.begin(), piece->positions.end());
        for (const std::uint32_t index : piece->indices) all.indices.push_back(base + index);
    }
    return all;
}

// The viewer's hook (RasterShape::viewTessellation): the camera's selection as one piece per patch,
// finer near the eye, watertight, and the same piece objects for patches selected again.
TEST(TerrainLod, ViewTessellationFollowsTheCameraAndReusesItsPieces) {
    const terrain::HeightFieldShape shape(makeSurface(9));
    const engine::ShapeView near = cameraView(glm::vec3(-120.0f, 30.0f, -120.0f), 2.0f);
    engine::ShapeView far = near;
    far.eye = glm::vec3(-1500.0f, 600.0f, -1500.0f);

    const engine::ViewPieces nearPieces = shape.viewTessellation(near);
    ASSERT_FALSE(nearPieces.empty());
    const engine::TriangleMesh nearMesh = joined(nearPieces);
    expectWatertight(nearMesh, 128.0f);
    EXPECT_EQ(nearMesh.triangleCount(), shape.lod().mesh(shape.lod().select(near)).triangleCount());

    EXPECT_EQ(shape.viewTessellation(near), nearPieces) << "the same view: the same pieces";
    engine::ShapeView nudged = near;
    nudged.eye.y += 1e-3f;
    EXPECT_EQ(shape.viewTessellation(nudged), nearPieces) << "a view that selects the same patches keeps the pieces";

    const engine::ViewPieces farPieces = shape.viewTessellation(far);
    ASSERT_FALSE(farPieces.empty());
    const engine::TriangleMesh farMesh = joined(farPieces);
    expectWatertight(farMesh, 128.0f);
    EXPECT_LT(4 * farMesh.triangleCount(), nearMesh.triangleCount()) << "far away the terrain is coarser";
    EXPECT_EQ(shape.viewTessellation(near), nearPieces) << "coming back: the cached pieces again";

    engine::ShapeView ortho = near;
    ortho.orthographic = true;
    ortho.pixelsPerUnit = 1080.0f / 300.0f;  // 300 m across the view's height
    EXPECT_EQ(joined(shape.viewTessellation(ortho)).triangleCount(),
              shape.lod().mesh(shape.lod().selectByError(2.0f * 300.0f / 1080.0f)).triangleCount());
}

}  // namespace

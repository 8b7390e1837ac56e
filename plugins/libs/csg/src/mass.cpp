#include <csg/mass.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace csg {

namespace {

// Raw moments about `origin`: volume, first moments, second moments xx yy zz xy xz yz.
struct Moments {
    double v = 0.0;
    glm::dvec3 first{0.0};
    double xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;
};

// The midpoint rule on an n x n grid of cells over the bounds, or, if `shifted`, on the grid
// moved by half a cell in x and y (n + 1 columns per axis, centred on the first grid's cell
// corners, so it still covers the bounds).
Moments integrate(const Solid& solid, int n, const glm::dvec3& origin, bool shifted) {
    Moments m;
    const Box& b = solid.bounds();
    if (b.empty() || n <= 0) return m;
    const glm::dvec3 extent = b.extent();
    const double hx = extent.x / n, hy = extent.y / n, area = hx * hy;
    // Rays start below the bounds: z = z0 + t.
    const double z0 = b.lower.z - 0.5 * extent.z - 1.0;
    const double tMax = 2.0 * extent.z + 2.0;
    const glm::dvec3 d(0.0, 0.0, 1.0);
    Workspace workspace;
    workspace.reserve(solid);
    const int columns = shifted ? n + 1 : n;
    const double offset = shifted ? 0.0 : 0.5;
    for (int j = 0; j < columns; ++j) {
        const double y = b.lower.y + (j + offset) * hy;
        for (int i = 0; i < columns; ++i) {
            const double x = b.lower.x + (i + offset) * hx;
            double length = 0.0, zFirst = 0.0, zSecond = 0.0;
            for (const Span& span : solid.spans({x, y, z0}, d, 0.0, tMax, workspace)) {
                // z relative to the origin, integrated exactly over the span.
                const double a = z0 + span.enter.t - origin.z, c = z0 + span.exit.t - origin.z;
                length += c - a;
                zFirst += 0.5 * (c * c - a * a);
                zSecond += (c * c * c - a * a * a) / 3.0;
            }
            if (length == 0.0) continue;
            const double rx = x - origin.x, ry = y - origin.y;
            m.v += area * length;
            m.first += area * glm::dvec3(rx * length, ry * length, zFirst);
            m.xx += area * (rx * rx + hx * hx / 12.0) * length;
            m.yy += area * (ry * ry + hy * hy / 12.0) * length;
            m.zz += area * zSecond;
            m.xy += area * rx * ry * length;
            m.xz += area * rx * zFirst;
            m.yz += area * ry * zFirst;
        }
    }
    return m;
}

void finish(const Moments& m, const glm::dvec3& origin, double& volume, glm::dvec3& centroid, glm::dmat3& inertia) {
    volume = m.v;
    if (m.v <= 0.0) {
        centroid = origin;
        inertia = glm::dmat3(0.0);
        return;
    }
    const glm::dvec3 c = m.first / m.v;  // relative to origin
    centroid = origin + c;
    // Second moments about the centroid (parallel-axis shift), then I = tr(C) E - C.
    const double cxx = m.xx - m.v * c.x * c.x, cyy = m.yy - m.v * c.y * c.y, czz = m.zz - m.v * c.z * c.z;
    const double cxy = m.xy - m.v * c.x * c.y, cxz = m.xz - m.v * c.x * c.z, cyz = m.yz - m.v * c.y * c.z;
    inertia = glm::dmat3(cyy + czz, -cxy, -cxz,  //
                         -cxy, cxx + czz, -cyz,  //
                         -cxz, -cyz, cxx + cyy);
}

}  // namespace

MassProperties massProperties(const Solid& solid, int resolution) {
    MassProperties result;
    result.resolution = std::max(2, resolution);
    const Box& b = solid.bounds();
    if (b.empty()) return result;
    const glm::dvec3 origin = 0.5 * (b.lower + b.upper);
    finish(integrate(solid, result.resolution, origin, false), origin, result.volume, result.centroid, result.inertia);
    // Two comparisons bound the error. Halving the resolution catches the smooth convergence;
    // but where faces run along the rays (a slab cut perpendicular to x) the columns inside a
    // face's strip can be the same fraction of it at N and N / 2, so that difference can be 0
    // while the result is a column width off. The grid shifted by half a cell sees the strip
    // differently, so their difference is of the size of that error.
    for (const auto& [n, shifted] : {std::pair{result.resolution / 2, false}, std::pair{result.resolution, true}}) {
        double otherVolume;
        glm::dvec3 otherCentroid;
        glm::dmat3 otherInertia;
        finish(integrate(solid, n, origin, shifted), origin, otherVolume, otherCentroid, otherInertia);
        result.volumeError = std::max(result.volumeError, std::abs(result.volume - otherVolume));
        result.centroidError = std::max(result.centroidError, glm::length(result.centroid - otherCentroid));
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r)
                result.inertiaError = std::max(result.inertiaError, std::abs(result.inertia[c][r] - otherInertia[c][r]));
    }
    return result;
}

}  // namespace csg

#pragma once

// Volume, centroid and inertia tensor of a solid (unit density).
//
// Method: parallel rays along +z through the centres of an N x N grid of cells covering the
// solid's bounds in x and y. Along each ray the solid's spans are exact (Solid::spans), so the
// z integrals of 1, z and z^2 are exact; only the x-y integration is a midpoint rule (with the
// exact second moment of each cell, h^2 / 12, for the x^2 and y^2 terms). The error estimate is
// the larger of two differences: from the same integrals at N / 2 (the midpoint rule's error at
// least halves when the spacing halves: O(h) at the solid's silhouette, O(h^2) elsewhere), and
// from the N x N grid shifted by half a cell. The second is needed where faces run along the
// rays: a strip between two such faces can hold the same fraction of columns at N and N / 2
// (a bar minus a slab gave 1.8125 at both N = 128 and 64 for an exact 1.8), while the shifted
// grid counts the strip's columns differently.

#include <csg/solid.h>

namespace csg {

struct MassProperties {
    double volume = 0.0;
    glm::dvec3 centroid{0.0};
    glm::dmat3 inertia{0.0};      // about the centroid, unit density
    double volumeError = 0.0;     // estimated bound on |volume - exact|
    double centroidError = 0.0;   // estimated bound on |centroid - exact| (length)
    double inertiaError = 0.0;    // estimated bound on the largest entry's error
    int resolution = 0;           // N
};

MassProperties massProperties(const Solid& solid, int resolution = 512);

}  // namespace csg

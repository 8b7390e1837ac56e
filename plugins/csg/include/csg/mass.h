#pragma once

// Volume, centroid and inertia tensor of a solid (unit density).
//
// Method: parallel rays along +z through the centres of an N x N grid of cells covering the
// solid's bounds in x and y. Along each ray the solid's spans are exact (Solid::spans), so the
// z integrals of 1, z and z^2 are exact; only the x-y integration is a midpoint rule (with the
// exact second moment of each cell, h^2 / 12, for the x^2 and y^2 terms). The same integrals at
// N / 2 give an error estimate: the midpoint rule's error at least halves when the spacing
// halves (it is O(h) at the solid's silhouette and O(h^2) elsewhere), so |M(N) - M(N/2)| bounds
// the error of M(N) whenever the convergence has set in (N >= 64 for the solids we model).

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

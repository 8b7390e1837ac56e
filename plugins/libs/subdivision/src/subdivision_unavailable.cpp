// The subdivision library without OpenSubdiv: readSettings() refuses the "subdivision" key at
// the key, so a Subdivider is never made from a scene; one made in code throws.

#include <subdivision/subdivision.h>

#include <engine/error.h>

namespace subdivision {

const bool kAvailable = false;

Subdivider::Subdivider(const Cage&, int, Surface) {
    throw engine::Error("subdivision: this build has no OpenSubdiv (Debian: libosd-dev)");
}

}  // namespace subdivision

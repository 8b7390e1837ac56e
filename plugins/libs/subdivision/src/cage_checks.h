#pragma once

#include <subdivision/subdivision.h>

namespace subdivision {

// Throws engine::Error for a cage OpenSubdiv cannot take or a level out of range (see the
// Subdivider constructor), before anything is refined.
void validateCage(const Cage& cage, int level, Surface surface);

}  // namespace subdivision

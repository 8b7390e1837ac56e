#pragma once

// An OBJ file's polygons kept as a subdivision cage (docs/subdivision.md): the faces as written,
// texture coordinates as face-varying data, and the subdivision tags of the OpenSubdiv OBJ
// convention (0-based vertex indices):
//   t crease 2/1/0 a b s          the edge a-b with sharpness s (10: infinitely sharp)
//   t crease n/1/0 v0 .. vn-1 s   the chain of edges v0-v1, ..., one sharpness for all
//   t crease n/(n-1)/0 ...        the chain, a sharpness per edge
//   t corner n/1/0 v.. s, n/n/0   corner sharpness of the vertices
// Other tags are skipped with a warning.

#include "import_report.h"

#include <subdivision/subdivision.h>

#include <tiny_obj_loader.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

namespace meshio {

// The cage of an OBJ file that tinyobjloader read without triangulating. materialSlot maps a
// tinyobj material id to the face's material slot (empty: no slots; ids outside it get
// defaultSlot). Throws engine::Error "<file>: line N: ..." for a bad tag or index.
subdivision::Cage objCage(const std::filesystem::path& file, std::string_view text, const tinyobj::attrib_t& attrib,
                          const std::vector<tinyobj::shape_t>& shapes, std::span<const std::uint32_t> materialSlot,
                          std::uint32_t defaultSlot, ImportReport& report);

}  // namespace meshio

// brepShape() of a csg plugin built without the csg_brep library (no CGAL or OpenVDB): the
// exact tree still renders; a scene that asks for the B-rep is told why it cannot have it.

#include "brep_shape.h"

namespace csg {

std::shared_ptr<engine::Shape> brepShape(ParsedSolid, const Representation&, const engine::Properties& properties) {
    throw properties.error("representation",
                           "\"brep\" is not available: this build of the csg plugin has no B-rep support (it was "
                           "built without CGAL and OpenVDB, see docs/csg.md); use \"exact\"");
}

}  // namespace csg

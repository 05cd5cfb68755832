#include "hexembed/core/types.hpp"

namespace hexembed {

const char* dim_name(Dim d) {
  switch (d) {
    case Dim::Vertex: return "vertex";
    case Dim::Curve: return "curve";
    case Dim::Surface: return "surface";
    case Dim::Volume: return "volume";
    case Dim::None: break;
  }
  return "none";
}

}  // namespace hexembed

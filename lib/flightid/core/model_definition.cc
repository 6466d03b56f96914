#include "flightid/core/model_definition.h"

namespace flightid {

std::string DeclaredQuantity::DisplayUnit() const {
  if (unit.to_si == 1.0 && !unit_text.empty()) return unit_text;
  return unit.dimension.SiUnit();
}

}  // namespace flightid

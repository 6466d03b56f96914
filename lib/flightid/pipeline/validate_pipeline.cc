#include "flightid/pipeline/validate_pipeline.h"

#include "flightid/io/parameter_table.h"

namespace flightid {

FitValidation ValidateFit(const FittedModel& fitted,
                          const std::string& reference_table,
                          const ValidationOptions& options) {
  const io::ParameterTable table = io::ReadParameterTable(reference_table);
  FitValidation v;
  v.point = OperatingPointOf(fitted);
  v.modes = ModesOf(fitted, v.point);
  v.report = Validate(fitted.fit, fitted.folder, v.modes, table, options);
  for (const auto& n : fitted.notes) v.report.notes.push_back(n);
  if (!fitted.model->is_affine()) {
    v.report.notes.push_back("modes at the " + v.point.description);
  }
  return v;
}

}  // namespace flightid

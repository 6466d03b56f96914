// libFuzzer target: model files (YAML and every expression), checked for units
// and compiled; experiment files and derivative tables from the same bytes.
// Each must be accepted or refused with an InputError.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "flightid/core/error.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/models/compiled_model.h"
#include "flightid/models/derivative_table.h"
#include "flightid/models/unit_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const flightid::ModelDefinition definition =
        flightid::io::ParseModelFile(text, "fuzz.yaml");
    try {
      flightid::CheckModelUnits(definition);
    } catch (const flightid::InputError&) {
    }
    flightid::CompiledModel model(definition);
  } catch (const flightid::InputError&) {
  }
  try {
    flightid::InterpretDerivativeTable(
        flightid::io::ParseParameterTable(text, "fuzz.csv"));
  } catch (const flightid::InputError&) {
  }
  // Experiment files are read from disk (paths resolve against the file).
  static const std::string path = "/tmp/flightid_fuzz_experiment.yaml";
  std::ofstream(path, std::ios::binary) << text;
  try {
    flightid::io::ReadExperimentFile(path);
  } catch (const flightid::InputError&) {
  }
  return 0;
}

flightid_add_library(core
  SOURCES cleanup_on_signal.cc error.cc expression.cc json_writer.cc memory.cc model_definition.cc names.cc output_set.cc sha256.cc units.cc state_space.cc
  DEPS Eigen3::Eigen)

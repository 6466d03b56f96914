flightid_add_library(core
  SOURCES cleanup_on_signal.cc csv_writer.cc error.cc experiment_spec.cc expression.cc fit_options.cc fit_summary.cc format.cc inputs_read.cc json_writer.cc internal/general_format.cc memory.cc model_definition.cc names.cc output_set.cc output_files.cc output_folder_reader.cc internal/output_set_support.cc parallel_for.cc parameter_set.cc sha256.cc state_space.cc units.cc
  DEPS Eigen3::Eigen
  PRIVATE_DEPS Threads::Threads)

# flightid/core/version.h: the project version and the commit of the source tree, refreshed at
# every build (cmake/write_version.cmake).
set(version_header ${PROJECT_BINARY_DIR}/generated/flightid/core/version.h)
add_custom_target(flightid_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in -DOUTPUT=${version_header}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${version_header}
  COMMENT "flightid version")
add_dependencies(flightid_core flightid_version)
target_include_directories(flightid_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
install(FILES ${version_header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flightid/core)

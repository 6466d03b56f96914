# flightid_add_library(<layer> SOURCES ... [DEPS ...] [INSTALL_INTERNAL])
#   One static library per layer of lib/flightid/, target flightid_<layer>, alias flightid::<layer>.
#   DEPS are PUBLIC: a PUBLIC link means "may include" (the layer order is in lib/flightid/README.md).
#   The layer's headers are installed, but for its internal/ folder: those headers are the
#   implementation's. INSTALL_INTERNAL installs them too, for a layer whose public templates
#   include them (the SIMD kernels of models/ and simulate/): installed so the templates compile
#   in another project, still not part of the API.
set(FLIGHTID_WARNINGS -Wall -Wextra -Wpedantic)

function(flightid_add_library layer)
  cmake_parse_arguments(ARG "INSTALL_INTERNAL" "" "SOURCES;DEPS" ${ARGN})
  set(target flightid_${layer})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(flightid::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${target} PRIVATE ${FLIGHTID_WARNINGS})
  target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  install(TARGETS ${target} EXPORT flightidTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(ARG_INSTALL_INTERNAL)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flightid/${layer}
            FILES_MATCHING PATTERN "*.h")
  else()
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flightid/${layer}
            FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
  endif()
endfunction()

# flightid_add_test(<area> <file> [DEPS ...])
#   Builds tests/<area>/<file>.cc with the seeded test main; CTest name <area>/<file>.
function(flightid_add_test area file)
  cmake_parse_arguments(ARG "" "" "DEPS;LABELS" ${ARGN})
  set(target test_${area}_${file})
  add_executable(${target} ${file}.cc)
  target_compile_options(${target} PRIVATE ${FLIGHTID_WARNINGS})
  target_link_libraries(${target} PRIVATE flightid_test_main ${ARG_DEPS})
  add_test(NAME ${area}/${file} COMMAND ${target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${area}/${file} PROPERTIES
    ENVIRONMENT "FLIGHTID_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(ARG_LABELS)
    set_tests_properties(${area}/${file} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# flightid_add_library(<layer> SOURCES ... [DEPS ...] [PRIVATE_DEPS ...] [INSTALL_INTERNAL])
#   One static library per layer of lib/flightid/, target flightid_<layer>, alias flightid::<layer>.
#   DEPS are PUBLIC: what the layer's headers include (the layer order is in
#   lib/flightid/README.md); PRIVATE_DEPS what only its sources include. A layer links exactly
#   what it includes.
#   The layer's headers are installed, but for its internal/ folder: those headers are the
#   implementation's. INSTALL_INTERNAL installs them too, for a layer whose public templates
#   include them (the SIMD kernels of models/ and simulate/): installed so the templates compile
#   in another project, still not part of the API.
set(FLIGHTID_WARNINGS -Wall -Wextra -Wpedantic)

function(flightid_add_library layer)
  cmake_parse_arguments(ARG "INSTALL_INTERNAL" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target flightid_${layer})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(flightid::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${target} PRIVATE ${FLIGHTID_WARNINGS})
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  install(TARGETS ${target} EXPORT flightidTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(ARG_INSTALL_INTERNAL)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flightid/${layer}
            FILES_MATCHING PATTERN "*.h")
  else()
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flightid/${layer}
            FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
  endif()
endfunction()

# flightid_add_test(<area> <file> [DEPS ...] [LABELS ...] [LONG_CASES <gtest pattern>])
#   Builds tests/<area>/<file>.cc with the seeded test main; CTest name <area>/<file>. Its
#   ::testing::TempDir() is a folder of its own in the build tree (TEST_TMPDIR), so tests, and
#   two builds tested at once, never share temporary files. LONG_CASES: the cases matching the
#   pattern run as a second CTest entry <area>/<file>_long labelled `long` (the Release half of
#   make test runs them; the Sanitize half leaves them out), the rest as <area>/<file>.
function(flightid_add_test area file)
  cmake_parse_arguments(ARG "" "LONG_CASES" "DEPS;LABELS" ${ARGN})
  set(target test_${area}_${file})
  add_executable(${target} ${file}.cc)
  target_compile_options(${target} PRIVATE ${FLIGHTID_WARNINGS})
  target_link_libraries(${target} PRIVATE flightid_test_main ${ARG_DEPS})
  set(temp ${CMAKE_CURRENT_BINARY_DIR}/tmp/${file})
  file(MAKE_DIRECTORY ${temp})
  set(environment "FLIGHTID_SOURCE_DIR=${PROJECT_SOURCE_DIR};TEST_TMPDIR=${temp}/")
  if(ARG_LONG_CASES)
    add_test(NAME ${area}/${file} COMMAND ${target} --gtest_filter=-${ARG_LONG_CASES}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    add_test(NAME ${area}/${file}_long COMMAND ${target} --gtest_filter=${ARG_LONG_CASES}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${area}/${file}_long PROPERTIES ENVIRONMENT "${environment}"
                         LABELS "long;${ARG_LABELS}")
  else()
    add_test(NAME ${area}/${file} COMMAND ${target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  set_tests_properties(${area}/${file} PROPERTIES ENVIRONMENT "${environment}")
  if(ARG_LABELS)
    set_tests_properties(${area}/${file} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

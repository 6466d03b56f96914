# `import flightid`: the extension flightid._flightid (src/, pybind11) and the pure-Python package
# around it (flightid/*.py). python/ sits beside apps/, not in lib/flightid/: like the command
# line it is a client of every layer (pipeline included) and no layer may depend on it, and its
# sources are Python as much as C++.
#
# The package is assembled in the build tree, <build>/python/flightid, so PYTHONPATH=<build>/python
# imports it (the tests do), and `cmake --install` copies it to FLIGHTID_PYTHON_INSTALL_DIR under
# the prefix (Debian's python3 searches <prefix>/lib/python3.X/dist-packages for /usr/local).
# NO_EXTRAS: no link-time optimization of the module (the libraries it links are built without).
pybind11_add_module(flightid_python MODULE NO_EXTRAS
  src/module.cc src/model_bindings.cc src/experiment_bindings.cc src/fit_bindings.cc
  src/tool_bindings.cc)
set_target_properties(flightid_python PROPERTIES OUTPUT_NAME _flightid
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/flightid)
target_compile_options(flightid_python PRIVATE ${FLIGHTID_WARNINGS})
target_link_libraries(flightid_python PRIVATE flightid)

set(FLIGHTID_PYTHON_FILES __init__.py _batch.py _display.py)
foreach(file ${FLIGHTID_PYTHON_FILES})
  configure_file(flightid/${file} ${CMAKE_CURRENT_BINARY_DIR}/flightid/${file} COPYONLY)
endforeach()

set(FLIGHTID_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE PATH "Where `cmake --install` puts the Python package (relative to the prefix)")
install(TARGETS flightid_python LIBRARY DESTINATION ${FLIGHTID_PYTHON_INSTALL_DIR}/flightid)
list(TRANSFORM FLIGHTID_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/flightid/
     OUTPUT_VARIABLE python_sources)
install(FILES ${python_sources} DESTINATION ${FLIGHTID_PYTHON_INSTALL_DIR}/flightid)

if(FLIGHTID_BUILD_TESTS)
  # python3-pytest runs python/tests (make test installs it; the tests skip, saying so, where it
  # cannot). The Dask engine's test is its own ctest so that a machine without python3-dask and
  # python3-distributed shows it as skipped, not passed.
  set(pytest_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PYTHONDONTWRITEBYTECODE=1"
      "FLIGHTID_CLI=$<TARGET_FILE:flightid_cli>" "FLIGHTID_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  set(pytest ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py)
  add_test(NAME python/package COMMAND ${pytest} ${CMAKE_CURRENT_SOURCE_DIR}/tests
           --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/test_dask_batch.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME python/dask_batch COMMAND ${pytest} --needs=dask.distributed
           ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_dask_batch.py WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python/package python/dask_batch PROPERTIES ENVIRONMENT "${pytest_env}"
                       SKIP_RETURN_CODE 77)
  # The installed package imports from the prefix and fits (Mq of the NT-33A fit, test_fit.py).
  add_test(NAME python/install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_check.sh
           ${PROJECT_BINARY_DIR} ${Python_EXECUTABLE} ${FLIGHTID_PYTHON_INSTALL_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(python/install PROPERTIES PASS_REGULAR_EXPRESSION "Mq = -0.684788")
endif()

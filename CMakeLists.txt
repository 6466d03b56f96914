cmake_minimum_required(VERSION 3.18)
project(flightid VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Aircraft system identification: flight-dynamics models, Ceres estimation, validation")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Build type Sanitize: the test suite under AddressSanitizer (with LeakSanitizer) and
# UndefinedBehaviorSanitizer, every finding fatal (`make test` runs it in build-asan). UBSan's
# null, object-size and vptr checks are left to ASan (a null or out-of-bounds access is an ASan
# report) and alignment to Eigen's own alignment assertions, which this build keeps (no
# NDEBUG): those four checks doubled the build time of the Eigen/Ceres-heavy files.
# EIGEN_MALLOC_ALREADY_ALIGNED=1: Eigen turns its use of glibc's 16-byte aligned malloc off
# under ASan and stores an offset before each block instead; Debian's libceres (not
# instrumented) does not, and a matrix it allocates and our code frees would be misread.
set(CMAKE_CXX_FLAGS_SANITIZE
    "-O1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize=null,object-size,vptr,alignment -fno-sanitize-recover=all -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
    CACHE STRING "Compiler flags of the Sanitize build type")
set(CMAKE_EXE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined"
    CACHE STRING "Linker flags of the Sanitize build type")
set(CMAKE_SHARED_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined"
    CACHE STRING "Linker flags of the Sanitize build type")
mark_as_advanced(CMAKE_CXX_FLAGS_SANITIZE CMAKE_EXE_LINKER_FLAGS_SANITIZE
                 CMAKE_SHARED_LINKER_FLAGS_SANITIZE)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLIGHTID_BUILD_TESTS "Build the test suite" ON)
option(FLIGHTID_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FLIGHTID_BUILD_FUZZERS "Build the libFuzzer targets (clang only; see tests/fuzz)" OFF)

# Ceres before glog (Ceres 2.1 brings its own glog/gflags targets).
find_package(Ceres 2.1 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(gflags REQUIRED)
find_package(glog QUIET CONFIG)
find_package(yaml-cpp REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FlightidHelpers)
include(FlightidStaticLink)
include(GNUInstallDirs)

add_subdirectory(lib/flightid)
add_subdirectory(apps)

if(FLIGHTID_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(FLIGHTID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The Python package `import flightid` (python/, pybind11 from Debian: pybind11-dev with
# python3-pybind11). Debian's pybind11, numpy and dask are packages of /usr/bin/python3, which is
# preferred to another python3 earlier on PATH (a pyenv shim has none of them).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 QUIET CONFIG)
endif()
# ON by default where pybind11 is found, but not in the Sanitize build (an extension built with
# -fsanitize=address loads only into an interpreter started with the sanitizer runtime
# preloaded). A value that is still the default follows the default when it changes (pybind11
# installed after the first configure, as `make test` does); a value a user set stays.
if(pybind11_FOUND AND NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(python_default ON)
else()
  set(python_default OFF)
endif()
if(NOT DEFINED CACHE{FLIGHTID_BUILD_PYTHON} OR
   "${FLIGHTID_BUILD_PYTHON}" STREQUAL "${FLIGHTID_BUILD_PYTHON_DEFAULT}")
  set(FLIGHTID_BUILD_PYTHON ${python_default} CACHE BOOL
      "Build the Python package (python/; needs pybind11-dev and python3-pybind11)" FORCE)
endif()
set(FLIGHTID_BUILD_PYTHON_DEFAULT ${python_default} CACHE INTERNAL "")
if(FLIGHTID_BUILD_PYTHON)
  add_subdirectory(python)
elseif(FLIGHTID_BUILD_TESTS)
  add_test(NAME python/package COMMAND bash -c "echo 'SKIPPED: the Python package is not built (FLIGHTID_BUILD_PYTHON=OFF: no pybind11-dev, or the Sanitize build)'; exit 77")
  set_tests_properties(python/package PROPERTIES SKIP_RETURN_CODE 77)
endif()

if(FLIGHTID_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# Package export: another CMake project can find_package(flightid) and link flightid::flightid.
include(CMakePackageConfigHelpers)
install(EXPORT flightidTargets NAMESPACE flightid::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flightid)
configure_package_config_file(cmake/flightidConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flightidConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flightid)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flightidConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flightidConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/flightidConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flightid)

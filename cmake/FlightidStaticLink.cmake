# flightid_link_dependencies_statically(<executable>)
#   Links <executable> with the static archives of its third-party libraries (Debian's -dev
#   packages ship them beside the shared ones) and with the static libstdc++ and libgcc.
#
#   Why: `flightid` is a command that runs for tens of milliseconds. Ceres brings 26 shared
#   libraries (SuiteSparse, LAPACK, ATLAS, gfortran, OpenMP, glog, gflags; yaml-cpp is ours), and
#   the dynamic loader's work on them - mapping, relocating, one page fault per page it writes,
#   about 13 us each on the VM of bench/RESULTS.md - was 9 of the 15 ms `flightid help` took
#   (6.4 ms linked this way, perf stat, the same minutes). The archives hold the same code; only
#   libmetis (no archive on Debian 12), libunwind with its liblzma (their archives are not
#   position-independent code: a PIE cannot hold them, R_X86_64_32S relocations), the C
#   library, and libgfortran where gfortran is not installed stay shared.
#
#   How: the archives are put at the front of Ceres::ceres's link interface under the generator
#   expression $<TARGET_PROPERTY:FLIGHTID_STATIC_DEPENDENCIES>, which is evaluated on the target
#   being linked; so only targets with that property set link them, right after libceres.a,
#   before the shared libraries that the archives make unneeded (--as-needed drops those).
#   Tests, benchmarks and the Python module link as before. Where an archive is missing
#   (another distribution), the executable links dynamically and configure says so.
#
#   FLIGHTID_STATIC_DEPENDENCIES (option, ON): set OFF to link `flightid` dynamically. The
#   Sanitize build and non-GNU compilers always link dynamically (ASan needs the shared runtime).

option(FLIGHTID_STATIC_DEPENDENCIES
       "Link the flightid executable with the static archives of its dependencies (start-up)" ON)

set(FLIGHTID_STATIC_ARCHIVES "")
if(FLIGHTID_STATIC_DEPENDENCIES AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  # In link order: each archive before the ones whose symbols it uses.
  set(_flightid_system_archives
      spqr cholmod ccolamd camd colamd amd suitesparseconfig cxsparse lapack blas atlas
      yaml-cpp glog gflags)
  set(_flightid_missing "")
  foreach(name IN LISTS _flightid_system_archives)
    find_library(FLIGHTID_ARCHIVE_${name} NAMES lib${name}.a NO_CACHE)
    if(FLIGHTID_ARCHIVE_${name})
      list(APPEND FLIGHTID_STATIC_ARCHIVES ${FLIGHTID_ARCHIVE_${name}})
    else()
      list(APPEND _flightid_missing lib${name}.a)
    endif()
  endforeach()
  # The compiler's runtime libraries (LAPACK is Fortran; CHOLMOD uses OpenMP): the archive
  # where the compiler has it, else the shared runtime (libgfortran-12-dev, which holds
  # libgfortran.a, comes with gfortran and is not among flightid's packages).
  foreach(name_version gfortran:5 quadmath:0 gomp:1)
    string(REPLACE ":" ";" name_version "${name_version}")
    list(GET name_version 0 name)
    list(GET name_version 1 version)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${name}.a
                    OUTPUT_VARIABLE archive OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(IS_ABSOLUTE "${archive}" AND EXISTS "${archive}")
      list(APPEND FLIGHTID_STATIC_ARCHIVES ${archive})
    else()
      find_library(FLIGHTID_RUNTIME_${name} NAMES lib${name}.so.${version} ${name} NO_CACHE)
      if(FLIGHTID_RUNTIME_${name})
        list(APPEND FLIGHTID_STATIC_ARCHIVES ${FLIGHTID_RUNTIME_${name}})
      else()
        list(APPEND _flightid_missing lib${name})
      endif()
    endif()
  endforeach()
  find_library(FLIGHTID_METIS NAMES metis libmetis.so.5 NO_CACHE)  # Debian 12: no libmetis-dev link
  find_library(FLIGHTID_UNWIND NAMES unwind NO_CACHE)
  if(NOT FLIGHTID_METIS OR NOT FLIGHTID_UNWIND)
    list(APPEND _flightid_missing "libmetis.so or libunwind.so")
  endif()
  if(_flightid_missing)
    message(STATUS "flightid links dynamically (no ${_flightid_missing}; the start-up is "
                   "about 9 ms longer, see cmake/FlightidStaticLink.cmake)")
    set(FLIGHTID_STATIC_ARCHIVES "")
  else()
    list(APPEND FLIGHTID_STATIC_ARCHIVES ${FLIGHTID_METIS} ${FLIGHTID_UNWIND} ${CMAKE_DL_LIBS})
    set(_flightid_when "$<BOOL:$<TARGET_PROPERTY:FLIGHTID_STATIC_DEPENDENCIES>>")
    set(_flightid_front "")
    foreach(archive IN LISTS FLIGHTID_STATIC_ARCHIVES)
      list(APPEND _flightid_front "$<${_flightid_when}:${archive}>")
    endforeach()
    get_target_property(_flightid_ceres_interface Ceres::ceres INTERFACE_LINK_LIBRARIES)
    set_property(TARGET Ceres::ceres PROPERTY INTERFACE_LINK_LIBRARIES
                 ${_flightid_front} ${_flightid_ceres_interface})
  endif()
endif()

function(flightid_link_dependencies_statically target)
  if(FLIGHTID_STATIC_ARCHIVES)
    set_target_properties(${target} PROPERTIES FLIGHTID_STATIC_DEPENDENCIES ON)
    target_link_options(${target} PRIVATE -Wl,--as-needed -static-libstdc++ -static-libgcc)
  endif()
endfunction()

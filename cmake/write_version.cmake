# Writes flightid/core/version.h from version.h.in with the project version and
# the git commit of the source tree ("+g<hash>", "-dirty" when the tree has
# uncommitted changes to tracked files; nothing outside a git checkout). Run at
# every build (lib/flightid/core/CMakeLists.txt); the header is rewritten only
# when its text changes, so a commit recompiles the two files that include it.
#   cmake -DSOURCE_DIR=... -DINPUT=... -DOUTPUT=... -DPROJECT_VERSION=... -P write_version.cmake
set(FLIGHTID_GIT_SUFFIX "")
find_program(GIT_EXECUTABLE git)
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0 AND commit)
    set(FLIGHTID_GIT_SUFFIX "+g${commit}")
    execute_process(COMMAND ${GIT_EXECUTABLE} -C "${SOURCE_DIR}" diff --quiet HEAD --
                    RESULT_VARIABLE dirty ERROR_QUIET)
    if(NOT dirty EQUAL 0)
      set(FLIGHTID_GIT_SUFFIX "${FLIGHTID_GIT_SUFFIX}-dirty")
    endif()
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}.tmp" @ONLY)
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUTPUT}.tmp" "${OUTPUT}")
file(REMOVE "${OUTPUT}.tmp")

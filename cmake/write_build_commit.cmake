# cmake -DSOURCE_DIR=... -DOUTPUT=... -P write_build_commit.cmake: writes OUTPUT, the definition
# of afsim::build_commit() (version.hpp), with the commit of SOURCE_DIR's git checkout, and
# rewrites it only when the commit changed, so a build after a commit recompiles one file and
# a build without one recompiles nothing. Run at every build (CMakeLists.txt, afsim_build_commit).
set(commit "")
find_program(GIT git)
if(GIT AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" rev-parse --short=7 HEAD
    OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
  if(failed)
    set(commit "")
  else()
    execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
      OUTPUT_VARIABLE changes ERROR_QUIET)
    if(NOT changes STREQUAL "")
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()
set(text "// Written by cmake/write_build_commit.cmake at build time; do not edit.
#include \"afsim/version.hpp\"
namespace afsim {
const char* build_commit() { return \"${commit}\"; }
}  // namespace afsim
")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()

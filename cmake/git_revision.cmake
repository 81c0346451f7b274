# Writes the generated version header at build time (not only at configure time), so that an
# incremental build after a commit records the revision it was built from in run.json and in
# checkpoints; "-dirty" marks uncommitted changes to tracked files. configure_file rewrites the
# header only when its text changes, so an unchanged revision recompiles nothing.
#   cmake -DSOURCE_DIR=... -DINPUT=version.h.in -DOUTPUT=version.h -DPROJECT_VERSION=x.y.z -P git_revision.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE ANODE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0)
  set(ANODE_GIT_REVISION "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE _git_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _git_dirty STREQUAL "")
    string(APPEND ANODE_GIT_REVISION "-dirty")
  endif()
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)

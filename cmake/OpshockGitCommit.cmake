# OPSHOCK_GIT_COMMIT: the commit the sources are at, for `opshock --version`; "unknown" when
# they are not a git checkout (a tarball) or git is missing. Read when CMake configures, and
# CMake configures again when HEAD or the branch it points to moves, so a build never names
# a commit it was not built from (local changes not yet committed are not marked).
set(OPSHOCK_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0 AND commit)
    set(OPSHOCK_GIT_COMMIT "${commit}")
    # The files whose change means a new commit: HEAD itself and, on a branch, its ref.
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE head_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    execute_process(COMMAND ${GIT_EXECUTABLE} symbolic-ref -q HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE branch_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    set(watched ${head_file})
    if(branch_ref)
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path ${branch_ref}
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                      OUTPUT_VARIABLE ref_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      list(APPEND watched ${ref_file})
    endif()
    foreach(file ${watched})
      if(NOT IS_ABSOLUTE "${file}")
        set(file "${PROJECT_SOURCE_DIR}/${file}")
      endif()
      if(EXISTS "${file}")
        set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                     "${file}")
      endif()
    endforeach()
  endif()
endif()

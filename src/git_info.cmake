# Writes OUTPUT (railquake/git_info.h) with `git describe --always --dirty` of SOURCE_DIR
# (and, for a dirty tree, the SHA-1 of `git diff HEAD`; untracked files are not in it),
# only when it changed (so that only what includes it is rebuilt). Run at every build.
find_package(Git QUIET)
set(describe "unknown")
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE out RESULT_VARIABLE rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND out)
    set(describe "${out}")
    # A dirty tree: "-dirty" alone would name every uncommitted state alike, so the hash of
    # the diff against HEAD (tracked files) tells them apart.
    if(describe MATCHES "-dirty$")
      execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" diff HEAD
                      OUTPUT_VARIABLE diff RESULT_VARIABLE rc2 ERROR_QUIET)
      if(rc2 EQUAL 0)
        string(SHA1 sha "${diff}")
        string(SUBSTRING "${sha}" 0 12 sha)
        set(describe "${describe}+${sha}")
      endif()
    endif()
  endif()
endif()
set(text "#pragma once\n// Generated at build time by src/git_info.cmake.\nnamespace railquake {\ninline constexpr const char* kGitDescribe = \"${describe}\";\n}  // namespace railquake\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# Fast unit and verification tests: tests/*_test.cpp. Slow ones: tests/slow/*_test.cpp,
# labelled "slow" (ctest -L slow / -LE slow).
file(GLOB RAILQUAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB RAILQUAKE_SLOW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow/*_test.cpp)

add_executable(railquake_tests ${RAILQUAKE_TEST_SOURCES})
target_link_libraries(railquake_tests PRIVATE railquake GTest::gtest_main SQLite::SQLite3)  # SQLite: foreign-file test
target_compile_definitions(railquake_tests PRIVATE
  RAILQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RAILQUAKE_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies"  # src/cli/cli_support.h, as the CLI has it
  RAILQUAKE_CLI="$<TARGET_FILE:railquake_cli>")
add_dependencies(railquake_tests railquake_cli)
# Synthesised waves are cached (io/synthesis_cache.h) in the build tree, not in $HOME.
gtest_discover_tests(railquake_tests PROPERTIES LABELS unit
                     ENVIRONMENT "RAILQUAKE_CACHE_DIR=${CMAKE_BINARY_DIR}/wave-cache" DISCOVERY_TIMEOUT 60)

if(RAILQUAKE_SLOW_TEST_SOURCES)
  add_executable(railquake_slow_tests ${RAILQUAKE_SLOW_TEST_SOURCES})
  target_link_libraries(railquake_slow_tests PRIVATE railquake GTest::gtest_main)
  if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
    set(RAILQUAKE_TEST_MPIEXEC "${MPIEXEC_EXECUTABLE}")
  else()
    set(RAILQUAKE_TEST_MPIEXEC "")
  endif()
  target_compile_definitions(railquake_slow_tests PRIVATE RAILQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RAILQUAKE_CLI="$<TARGET_FILE:railquake_cli>" RAILQUAKE_MPIEXEC="${RAILQUAKE_TEST_MPIEXEC}")
  add_dependencies(railquake_slow_tests railquake_cli)
  gtest_discover_tests(railquake_slow_tests PROPERTIES LABELS slow
                       ENVIRONMENT "RAILQUAKE_CACHE_DIR=${CMAKE_BINARY_DIR}/wave-cache" DISCOVERY_TIMEOUT 60)
endif()

# The folder layering (scripts/check-layers, README "Architecture"): the tree keeps it, and the
# check catches an include that points up.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Layers.IncludesPointDown
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-layers)
  add_test(NAME Layers.AnUpwardIncludeIsCaught
           COMMAND ${CMAKE_COMMAND} -DPYTHON=$<TARGET_FILE:Python3::Interpreter>
                   -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/check-layers
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_upward.cmake)
  set_tests_properties(Layers.IncludesPointDown Layers.AnUpwardIncludeIsCaught PROPERTIES LABELS unit)
endif()

# The C API from C (tests/c_api_smoke.c, compiled as C11: the header stays C).
add_executable(railquake_c_smoke c_api_smoke.c)
set_target_properties(railquake_c_smoke PROPERTIES C_STANDARD 11 LINKER_LANGUAGE CXX)
target_link_libraries(railquake_c_smoke PRIVATE railquake m)
add_test(NAME CApi.AnImplicitEulerDriverInCRocksTheBlock COMMAND railquake_c_smoke)
set_tests_properties(CApi.AnImplicitEulerDriverInCRocksTheBlock PROPERTIES LABELS unit)

# The Python module's tests (tests/python, pytest): the fast ones labelled unit, the
# cross-checks with scipy's integrators labelled slow.
add_executable(railquake_problem_values problem_values.cpp)
target_link_libraries(railquake_problem_values PRIVATE railquake)
if(TARGET railquake_python)
  set(RAILQUAKE_PYTEST_ENV
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RAILQUAKE_PROBLEM_VALUES=$<TARGET_FILE:railquake_problem_values>;RAILQUAKE_SOURCE_DIR=${PROJECT_SOURCE_DIR};RAILQUAKE_CACHE_DIR=${CMAKE_BINARY_DIR}/wave-cache")
  add_test(NAME Python.ProblemInterface
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_problem.py)
  add_test(NAME Python.ExternalSolversReproduceTheReferences
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_cross_check.py)
  set_tests_properties(Python.ProblemInterface PROPERTIES LABELS unit ENVIRONMENT "${RAILQUAKE_PYTEST_ENV}")
  set_tests_properties(Python.ExternalSolversReproduceTheReferences PROPERTIES LABELS slow ENVIRONMENT "${RAILQUAKE_PYTEST_ENV}")
  add_dependencies(railquake_tests railquake_python railquake_problem_values railquake_c_smoke)
endif()

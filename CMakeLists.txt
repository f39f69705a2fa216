cmake_minimum_required(VERSION 3.25)
project(railquake VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Train-structure seismic derailment simulation (IDA+KLU, Newmark)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(BUILD_TESTING "Build the GoogleTest suite" ON)
option(BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(RAILQUAKE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RAILQUAKE_FUZZ "Build the libFuzzer harnesses of the readers (clang; tests/fuzz)" OFF)
set(RAILQUAKE_SUNDIALS_PREFIX "/opt/railquake/sundials-6.4.1" CACHE PATH
    "Where scripts/build-sundials installed the optimised SUNDIALS 6.4.1")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(RAILQUAKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RAILQUAKE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "railquake: RAILQUAKE_FUZZ needs clang (libFuzzer): use the 'fuzz' preset")
  endif()
  # The library is instrumented for coverage and the sanitizers; the harnesses link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- SUNDIALS: the optimised build of scripts/build-sundials, the one path -------------
# Debian's libsundials is compiled without optimisation (IDA + KLU 1.6-1.8x slower on the
# rail model, benchmarks/results/sundials_*.csv), so it is used only on explicit request:
# -DRAILQUAKE_ALLOW_DEBIAN_SUNDIALS=ON (benchmarks/compare-sundials-builds does). What a
# binary actually loads is printed by `railquake --version` and written into every result.
set(railquake_allow_debian_default OFF)
if("$ENV{RAILQUAKE_ALLOW_DEBIAN_SUNDIALS}" STREQUAL "1")
  set(railquake_allow_debian_default ON)  # as scripts/build-sundials takes it
endif()
option(RAILQUAKE_ALLOW_DEBIAN_SUNDIALS
       "Fall back to Debian's unoptimised libsundials when the optimised build is missing"
       ${railquake_allow_debian_default})
find_package(SUNDIALS 6.4 CONFIG QUIET PATHS "${RAILQUAKE_SUNDIALS_PREFIX}" NO_DEFAULT_PATH)
if(SUNDIALS_FOUND)
  set(RAILQUAKE_SUNDIALS_BUILD "optimised (${SUNDIALS_DIR})")
elseif(RAILQUAKE_ALLOW_DEBIAN_SUNDIALS)
  find_package(SUNDIALS 6.4 CONFIG REQUIRED)
  set(RAILQUAKE_SUNDIALS_BUILD "Debian's, unoptimised (${SUNDIALS_DIR})")
  message(WARNING "railquake: using Debian's libsundials, built without optimisation "
                  "(RAILQUAKE_ALLOW_DEBIAN_SUNDIALS=ON).")
else()
  message(FATAL_ERROR "railquake: the optimised SUNDIALS 6.4.1 is not in "
                      "${RAILQUAKE_SUNDIALS_PREFIX}. Run scripts/build-sundials (as root) to build it "
                      "from Debian's source package, or set RAILQUAKE_SUNDIALS_PREFIX to where it is. "
                      "(-DRAILQUAKE_ALLOW_DEBIAN_SUNDIALS=ON uses Debian's unoptimised libsundials-dev "
                      "instead.)")
endif()
message(STATUS "railquake: SUNDIALS ${SUNDIALS_VERSION} ${RAILQUAKE_SUNDIALS_BUILD}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Ceres 2.1 REQUIRED)  # fragility fits (analysis/fragility.h)
find_package(SQLite3 REQUIRED)    # the study store (study/study_store.h)
# MPI is optional: `railquake study run` under mpirun distributes cases over ranks.
option(RAILQUAKE_WITH_MPI "Build the MPI study runner when MPI is found" ON)
if(RAILQUAKE_WITH_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(MPI_C_FOUND)
  message(STATUS "railquake: MPI study runner on (${MPI_C_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "railquake: MPI study runner off (MPI not found or RAILQUAKE_WITH_MPI=OFF)")
endif()
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# --- the library ----------------------------------------------------------------------
file(GLOB RAILQUAKE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
list(FILTER RAILQUAKE_SOURCES EXCLUDE REGEX ".*/src/cli/.*\\.cpp$")
list(FILTER RAILQUAKE_SOURCES EXCLUDE REGEX ".*/src/python/.*\\.cpp$")

# The multibody kernels run in every residual and Jacobian: finite rotations are small
# Eigen products at every connector end, the contacts are ceres::Jet AD. Unoptimised they
# made the Debug test suite's coupled studies 8x slower (a 3-case study: 372 s of CPU
# against 5 s in Release), so Debug builds compile these few files with -O2 as well
# (debug info kept; asserts and the sanitizers still apply).
set(RAILQUAKE_HOT_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/src/elements/body.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/vehicle/connector.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/vehicle/connector_law.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/elements/rigid_body.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/wheel_rail_contact.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/post_derailment.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/system/assembler.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/problem/problem.cpp)  # the explicit form's LU, per call from Python
set_source_files_properties(${RAILQUAKE_HOT_SOURCES} PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Debug>:-O2>")
# A catalogue name (problem/problem.h) is looked up here unless $RAILQUAKE_PROBLEMS says.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/problem/problem.cpp APPEND PROPERTY
  COMPILE_DEFINITIONS "RAILQUAKE_PROBLEMS_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/problems\"")

configure_file(src/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/railquake/version.h @ONLY)

# The code's identity (git describe) is part of every study case's input hash.
set(RAILQUAKE_GIT_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/railquake/git_info.h)
add_custom_target(railquake_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUTPUT=${RAILQUAKE_GIT_INFO}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/src/git_info.cmake
  BYPRODUCTS ${RAILQUAKE_GIT_INFO}
  VERBATIM)

add_library(railquake ${RAILQUAKE_SOURCES})
add_library(railquake::railquake ALIAS railquake)
# Position-independent: the Python module (src/python) links it into a shared object.
set_target_properties(railquake PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(railquake railquake_git_info)
target_include_directories(railquake PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(railquake PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(railquake
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp Ceres::ceres SQLite::SQLite3
          SUNDIALS::ida_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsoldense_shared)
set_target_properties(railquake PROPERTIES
  BUILD_RPATH "${SUNDIALS_DIR}/../.."
  INSTALL_RPATH "${SUNDIALS_DIR}/../..")

file(GLOB RAILQUAKE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(railquake_cli ${RAILQUAKE_CLI_SOURCES})
set_target_properties(railquake_cli PROPERTIES OUTPUT_NAME railquake
  INSTALL_RPATH "${SUNDIALS_DIR}/../..")
target_link_libraries(railquake_cli PRIVATE railquake CLI11::CLI11)
target_compile_definitions(railquake_cli PRIVATE
  RAILQUAKE_STUDIES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/studies")
target_compile_options(railquake_cli PRIVATE -Wall -Wextra -Wpedantic)
if(MPI_C_FOUND)
  target_link_libraries(railquake_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(railquake_cli PRIVATE RAILQUAKE_HAVE_MPI=1)
endif()

# --- the Python module `railquake` (src/python, benchmarks/problems/README.md) --------------
# Built when Python 3 with its headers and pybind11 are found (Debian: python3-dev,
# pybind11-dev); importable from the build tree with PYTHONPATH=<build>/python.
option(RAILQUAKE_PYTHON "Build the Python module (pybind11)" ON)
if(RAILQUAKE_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(RAILQUAKE_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/python/railquake)
    pybind11_add_module(railquake_python MODULE src/python/module.cpp)
    set_target_properties(railquake_python PROPERTIES OUTPUT_NAME _railquake
      LIBRARY_OUTPUT_DIRECTORY ${RAILQUAKE_PYTHON_DIR}
      BUILD_RPATH "${SUNDIALS_DIR}/../.." INSTALL_RPATH "${SUNDIALS_DIR}/../..")
    target_link_libraries(railquake_python PRIVATE railquake)
    target_compile_options(railquake_python PRIVATE -Wall -Wextra $<$<CONFIG:Debug>:-O2>)
    add_custom_command(TARGET railquake_python POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E copy_if_different
              ${CMAKE_CURRENT_SOURCE_DIR}/src/python/railquake/__init__.py ${RAILQUAKE_PYTHON_DIR}/__init__.py)
    set(RAILQUAKE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
        "Where `cmake --install` puts the railquake Python package (relative to the prefix)")
    install(TARGETS railquake_python LIBRARY DESTINATION ${RAILQUAKE_PYTHON_INSTALL_DIR}/railquake)
    install(FILES src/python/railquake/__init__.py DESTINATION ${RAILQUAKE_PYTHON_INSTALL_DIR}/railquake)
    message(STATUS "railquake: the Python module is built (${Python3_EXECUTABLE})")
  else()
    message(STATUS "railquake: Python 3 development files or pybind11 not found: no Python module")
  endif()
endif()

# --- install + exported config ---------------------------------------------------------
install(TARGETS railquake railquake_cli EXPORT railquakeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/railquake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/railquake/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/railquake)
install(EXPORT railquakeTargets NAMESPACE railquake::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/railquake)
configure_package_config_file(src/railquakeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/railquakeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/railquake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/railquakeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/railquakeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/railquakeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/railquake)

# --- tests and benchmarks --------------------------------------------------------------
if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(RAILQUAKE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Google Benchmark programs (style.md, "benchmarks"): each states its protocol at the top.
# Build with -DBUILD_BENCHMARKS=ON -DCMAKE_BUILD_TYPE=Release; benchmarks/run-all builds and
# runs them all, benchmarks/compare-sundials-builds compares the two SUNDIALS builds.
find_package(benchmark REQUIRED)

foreach(name bench_linear_solver bench_work_precision bench_train bench_motion bench_structure bench_coupled bench_study_store bench_problem)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE railquake benchmark::benchmark)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(${name} PRIVATE
    RAILQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Work-precision and scaling driver (its own CSV; no Google Benchmark): bench_integrators.cpp.
add_executable(bench_integrators bench_integrators.cpp)
target_link_libraries(bench_integrators PRIVATE railquake)
target_compile_options(bench_integrators PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(bench_integrators PRIVATE RAILQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The cost of one implicit step on the coupled sub case against its floor (its own CSV).
add_executable(bench_step_cost bench_step_cost.cpp)
target_link_libraries(bench_step_cost PRIVATE railquake SUNDIALS::sunlinsolklu_shared SUNDIALS::nvecserial_shared)
target_compile_options(bench_step_cost PRIVATE -Wall -Wextra -Wpedantic)
# The reduced Newton system's solver is internal to the library (src/integrators/reduced_klu.h).
target_include_directories(bench_step_cost PRIVATE ${PROJECT_SOURCE_DIR}/src/integrators)
target_compile_definitions(bench_step_cost PRIVATE RAILQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One libFuzzer binary per reader (fuzz_targets.h), built by the "fuzz" preset only.
foreach(target at2 knet two_column model vehicle line study hazard counts synthesis shake_table)
  add_executable(fuzz_${target} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE RAILQUAKE_FUZZ_TARGET="${target}")
  target_link_libraries(fuzz_${target} PRIVATE railquake)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# libFuzzer targets (clang only): scripts/fuzz.sh builds and runs them.
foreach(target scene obj ply gltf rays image pbrt mitsuba)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE kousen_core)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

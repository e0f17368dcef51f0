# libFuzzer targets (scripts/fuzz.sh): built only with -DRAILDYN_FUZZ=ON and clang.
foreach(target fuzz_case fuzz_csv)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE raildyn_commands)
  target_compile_definitions(${target} PRIVATE RAILDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

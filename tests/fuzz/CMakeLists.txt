# libFuzzer targets (clang only): ./scripts/fuzz builds them in build-fuzz/ and runs them.
foreach(target frame_decoder)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE forcelink_protocol)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_compile_options(forcelink_protocol PRIVATE -fsanitize=fuzzer-no-link,address,undefined)

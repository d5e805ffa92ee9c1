# The libFuzzer target (BVKIT_BUILD_FUZZ=ON, clang): tests/fuzz/README.md.
add_executable(fuzz_bvkit fuzz_bvkit.cc)
target_link_libraries(fuzz_bvkit PRIVATE bvkit_testing)
target_link_options(fuzz_bvkit PRIVATE -fsanitize=fuzzer)

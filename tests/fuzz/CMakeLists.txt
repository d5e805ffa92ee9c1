# The libFuzzer target (BVKIT_BUILD_FUZZ=ON, clang): tests/fuzz/README.md.
add_executable(fuzz_bvkit fuzz_bvkit.cc)
target_link_libraries(fuzz_bvkit PRIVATE bvkit_testing)
target_link_options(fuzz_bvkit PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_partials fuzz_partials.cc)
target_link_libraries(fuzz_partials PRIVATE bvkit_testing)
target_link_options(fuzz_partials PRIVATE -fsanitize=fuzzer)

# Fuzz targets: every tests/fuzz/fuzz_<reader>.cpp defines LLVMFuzzerTestOneInput for one reader and links
# against the library named on its first line as `// fuzz-link: hexembed::<module> ...`.
# With clang and -DHEXEMBED_BUILD_FUZZ=ON each becomes a libFuzzer binary; in any build, tests/CMakeLists.txt
# also builds a replay binary per target (replay_main.cpp) that runs the seeds in tests/fuzz/seeds/<name>/
# plus deterministic mutations of them, so CI exercises every reader on garbage without needing clang.

# DOME_FUZZ: libFuzzer harnesses of every parser a user can feed (tests/fuzz,
# docs/FUZZING.md). libFuzzer ships with clang only, so the option refuses any
# other compiler at configure time rather than failing at the first link.
# With it on, dome_target_options instruments every library for coverage
# (-fsanitize=fuzzer-no-link: the fuzzer's guidance comes from the parsers'
# own branches), and only the harnesses link libFuzzer's main
# (-fsanitize=fuzzer). Use it with DOME_SANITIZE, which turns memory errors
# and undefined behaviour into findings instead of silent corruption.
option(DOME_FUZZ "Build the libFuzzer harnesses (clang only; use with DOME_SANITIZE)" OFF)

if(DOME_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR
      "DOME_FUZZ needs clang (libFuzzer, -fsanitize=fuzzer), but the C++ compiler is "
      "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a fresh build directory with clang:\n"
      "  rm -rf build-asan && CXX=clang++ cmake -S . -B build-asan -DDOME_SANITIZE=ON -DDOME_FUZZ=ON\n"
      "(Debian: apt-get install clang libclang-rt-14-dev; cmake/setup.sh installs both.)")
  endif()
  if(NOT DOME_BUILD_TESTS)
    message(FATAL_ERROR "DOME_FUZZ builds its harnesses in tests/fuzz: it needs DOME_BUILD_TESTS=ON")
  endif()
  if(NOT DOME_SANITIZE)
    message(WARNING "DOME_FUZZ without DOME_SANITIZE: memory errors and undefined behaviour go unnoticed")
  endif()
endif()

# libFuzzer harnesses (clang only; -DSOFTIK_BUILD_FUZZERS=ON, see the `fuzz` preset): one
# executable per target of fuzz_targets.hpp. The whole build is instrumented for coverage
# (-fsanitize=fuzzer-no-link, set in the top-level CMakeLists.txt) and, with SOFTIK_SANITIZE, ASan
# + UBSan. Run: build/fuzz/tests/fuzz/scene_fuzzer -dict=tests/fuzz/scene.dict CORPUS_DIR...
# .ci/run runs each for a fixed time (tests/fuzz/run.sh).
add_library(softik_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(softik_fuzz_targets PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_fuzz_targets PUBLIC softik_app)
foreach(_t scene waypoints expression png image_diff)
  add_executable(${_t}_fuzzer ${_t}_fuzzer.cpp)
  target_link_libraries(${_t}_fuzzer PRIVATE softik_fuzz_targets)
  target_link_options(${_t}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()

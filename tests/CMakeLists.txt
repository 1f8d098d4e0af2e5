# Tests mirror the sources (core/ik_solver.cpp -> tests/core/ik_solver_test.cpp); one GoogleTest
# executable per folder. Benchmarks (tests/bench) are built but not run by ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

# softik_test_folder(NAME folder LIBS ...): every *_test.cpp in the folder into one executable.
function(softik_test_folder name folder)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT _tests)
    return()
  endif()
  add_executable(${name} ${_tests})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SOFTIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SOFTIK_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    SOFTIK_BINARY="$<TARGET_FILE:softik>")
  add_dependencies(${name} softik)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "SOFTIK_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

softik_test_folder(softik_core_tests core softik_core)
softik_test_folder(softik_app_tests app softik_app)
softik_test_folder(softik_render_tests render softik_render PkgConfig::IMGUI)  # stb_truetype for text_layout_test
softik_test_folder(softik_report_tests report softik_report)
add_subdirectory(slurm)
# The fuzz targets' corpus and regression inputs, replayed through the same code (tests/fuzz).
softik_test_folder(softik_fuzz_replay_tests fuzz softik_app)
target_sources(softik_fuzz_replay_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_targets.cpp)

if(SOFTIK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

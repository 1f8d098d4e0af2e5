# The Slurm path of `softik nightly` on a real single-node Slurm (slurm-wlm, munge): one ctest
# entry, one cluster, every night submitted at once (see slurm_nightly_test.cpp). It skips (ctest:
# "Skipped", with the reason) when the daemons cannot start; with SOFTIK_REQUIRE_SLURM=1 (.ci/run)
# that is a failure instead.
add_executable(softik_slurm_tests slurm_nightly_test.cpp slurm_docs_test.cpp local_slurm.cpp)
target_link_libraries(softik_slurm_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(softik_slurm_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(softik_slurm_tests PRIVATE
  SOFTIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SOFTIK_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  SOFTIK_BINARY="$<TARGET_FILE:softik>")
add_dependencies(softik_slurm_tests softik)
add_test(NAME slurm.nightly COMMAND softik_slurm_tests --gtest_filter=SlurmNightly.*)
set_tests_properties(slurm.nightly PROPERTIES LABELS slurm TIMEOUT 300
  SKIP_REGULAR_EXPRESSION "softik slurm test skipped:")
add_test(NAME slurm.docs COMMAND softik_slurm_tests --gtest_filter=SlurmDocs.*)
set_tests_properties(slurm.docs PROPERTIES LABELS slurm)

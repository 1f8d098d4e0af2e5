# Google Benchmark targets: built by default, never run by ctest. Run e.g.
#   build/release/tests/bench/ik_bench --benchmark_min_time=0.5
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(_b IN LISTS _benches)
  get_filename_component(_name ${_b} NAME_WE)
  add_executable(${_name} ${_b})
  target_link_libraries(${_name} PRIVATE softik_app benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(${_name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${_name} PRIVATE SOFTIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

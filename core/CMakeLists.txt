# core: pure math (Eigen, NLopt, muparser). No I/O, no drawing, no printing.
file(GLOB _core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softik_core STATIC ${_core_sources})
target_include_directories(softik_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_core PUBLIC Eigen3::Eigen PkgConfig::NLOPT PkgConfig::MUPARSER Threads::Threads)

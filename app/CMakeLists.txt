# app: the CLI (one file per subcommand), the scene loader, the pipeline, exit codes.
file(GLOB _app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _app_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(softik_app STATIC ${_app_sources})
target_include_directories(softik_app PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(softik_app PUBLIC softik_report softik_render softik_core softik_assets
  PkgConfig::TOMLPP CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
add_executable(softik main.cpp)
target_link_libraries(softik PRIVATE softik_app)

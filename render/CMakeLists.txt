# render: draw lists (no GL) and the GL pass (OSMesa), PNG and MP4 writers.
file(GLOB _render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softik_render STATIC ${_render_sources})
target_include_directories(softik_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_render PUBLIC softik_core softik_assets
  PRIVATE PkgConfig::OSMESA PkgConfig::IMGUI PkgConfig::LIBAV ZLIB::ZLIB Threads::Threads)

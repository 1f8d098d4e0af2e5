# render: draw lists (no GL), the GL pass (OSMesa) and the MP4 writer; images and PNG files come
# from the media library beneath (render/media, its own target).
file(GLOB _render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softik_render STATIC ${_render_sources})
target_include_directories(softik_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_render PUBLIC softik_media softik_core softik_assets
  PRIVATE PkgConfig::OSMESA PkgConfig::IMGUI PkgConfig::LIBAV Threads::Threads)

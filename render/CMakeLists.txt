# render: the CPU side (draw lists, cameras, layout, the plot generator and its SVG back end, run
# data; no GL: softik_render_cpu) and the GL pass (OSMesa), PNG and MP4 writers (softik_render).
set(_render_gl_sources frame_renderer.cpp gl_context.cpp imgui_impl_opengl3.cpp movie.cpp png_io.cpp
    video_encoder.cpp figure_draw.cpp)
file(GLOB _render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(_render_cpu_sources ${_render_sources})
foreach(_f ${_render_gl_sources})
  list(REMOVE_ITEM _render_cpu_sources ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
endforeach()
add_library(softik_render_cpu STATIC ${_render_cpu_sources})
target_include_directories(softik_render_cpu PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_render_cpu PUBLIC softik_core softik_assets PRIVATE PkgConfig::IMGUI)
list(TRANSFORM _render_gl_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(softik_render STATIC ${_render_gl_sources})
target_include_directories(softik_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_render PUBLIC softik_render_cpu softik_core softik_assets
  PRIVATE PkgConfig::OSMESA PkgConfig::IMGUI PkgConfig::LIBAV ZLIB::ZLIB Threads::Threads)

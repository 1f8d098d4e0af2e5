# render: the CPU side (draw lists, cameras, layout, the plot generator and its SVG back end, run
# data, settings; no GL: softik_render_cpu) and the GL pass (OSMesa), the MP4 writer and probe
# (softik_render). Images and PNG files come from the media library beneath (render/media, its
# own target).
set(_render_gl_sources frame_renderer.cpp gl_context.cpp movie.cpp video_encoder.cpp video_probe.cpp
    figure_draw.cpp)
file(GLOB _render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(_render_cpu_sources ${_render_sources})
foreach(_f ${_render_gl_sources})
  list(REMOVE_ITEM _render_cpu_sources ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
endforeach()
add_library(softik_render_cpu STATIC ${_render_cpu_sources})
target_include_directories(softik_render_cpu PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_render_cpu PUBLIC softik_media softik_core softik_assets PRIVATE PkgConfig::IMGUI)
list(TRANSFORM _render_gl_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(softik_render STATIC ${_render_gl_sources})
target_include_directories(softik_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_render PUBLIC softik_render_cpu softik_media softik_core softik_assets
  PRIVATE PkgConfig::OSMESA PkgConfig::IMGUI PkgConfig::LIBAV Threads::Threads)

# Dear ImGui's OpenGL3 backend, compiled from the source Debian ships with libimgui-dev (the
# prebuilt backend in libimgui.a loads libGL.so.1 and fails under OSMesa), with the custom-loader
# define and the GL prototypes of imgui_gl_loader.h, which libOSMesa resolves.
find_file(SOFTIK_IMGUI_OPENGL3_SOURCE imgui_impl_opengl3.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
target_sources(softik_render PRIVATE ${SOFTIK_IMGUI_OPENGL3_SOURCE})
set_source_files_properties(${SOFTIK_IMGUI_OPENGL3_SOURCE} PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM=1
  COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/imgui_gl_loader.h;-Wno-unused-parameter;-Wno-unused-function"
  INCLUDE_DIRECTORIES /usr/include/imgui/backends)

# render: draw lists (no GL), the GL pass (OSMesa) and the MP4 writer; images and PNG files come
# from the media library beneath (render/media, its own target).
file(GLOB _render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softik_render STATIC ${_render_sources})
target_include_directories(softik_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_render PUBLIC softik_media softik_core softik_assets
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

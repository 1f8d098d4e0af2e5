// The OpenGL "loader" of Dear ImGui's OpenGL3 backend, force-included into Debian's copy of the
// backend source (render/CMakeLists.txt): OSMesa exports every GL entry point, so the core
// profile's prototypes are all the backend needs (IMGUI_IMPL_OPENGL_LOADER_CUSTOM).
#pragma once
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

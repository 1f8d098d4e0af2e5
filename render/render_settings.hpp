#pragma once
// What a scene's [render] table says. Fields are added by the renderer owner.
#include <string>

namespace softik::render {

struct RenderSettings {
  int width = 1280;
  int height = 720;
  int fps = 30;
  int msaa = 4;
  std::string camera = "iso";
};

}  // namespace softik::render

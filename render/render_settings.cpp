// Translation unit for render_settings.hpp (keeps the library non-empty).
#include "render/render_settings.hpp"

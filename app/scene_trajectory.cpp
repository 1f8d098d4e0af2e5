// [trajectory] table (placeholder).
#include "app/scene_sections.hpp"
namespace softik::app {
void load_trajectory_section(TomlSection&, Scene&) {}
void write_trajectory_section(const Scene&, toml::table&) {}
}  // namespace softik::app

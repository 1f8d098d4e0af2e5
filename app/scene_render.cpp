// Scene tables owned by the render stage (placeholder: defaults only until its issue lands).
#include "app/scene_sections.hpp"

namespace softik::app {

void load_render_section(TomlSection& /*root*/, Scene& /*scene*/) {}

void write_render_section(const Scene& /*scene*/, toml::table& /*root*/) {}

}  // namespace softik::app

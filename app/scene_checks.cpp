// Scene tables owned by the checks stage (placeholder: defaults only until its issue lands).
#include "app/scene_sections.hpp"

namespace softik::app {

void load_checks_section(TomlSection& /*root*/, Scene& /*scene*/) {}

void write_checks_section(const Scene& /*scene*/, toml::table& /*root*/) {}

}  // namespace softik::app

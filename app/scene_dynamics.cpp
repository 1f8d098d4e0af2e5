// Scene tables owned by the dynamics stage (placeholder: defaults only until its issue lands).
#include "app/scene_sections.hpp"

namespace softik::app {

void load_dynamics_sections(TomlSection& /*root*/, Scene& /*scene*/) {}

void write_dynamics_sections(const Scene& /*scene*/, toml::table& /*root*/) {}

}  // namespace softik::app

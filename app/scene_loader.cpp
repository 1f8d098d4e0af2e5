// Scene loader (placeholder).
#include "app/scene_loader.hpp"
namespace softik::app {
Result<Scene> load_scene_file(const std::filesystem::path&) { return invalid_input("not implemented"); }
Result<Scene> load_scene_text(std::string_view, const std::string&) { return invalid_input("not implemented"); }
Result<Scene> load_default_scene() { return invalid_input("not implemented"); }
Result<Scene> load_scene_argument(const std::string&) { return invalid_input("not implemented"); }
std::string resolved_scene_toml(const Scene&) { return ""; }
}  // namespace softik::app

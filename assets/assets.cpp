#include "assets/assets.hpp"

namespace softik::assets {

std::optional<std::string_view> find(std::string_view path) {
  const auto& files = embedded_files();
  auto it = files.find(path);
  if (it == files.end()) return std::nullopt;
  return it->second;
}

}  // namespace softik::assets

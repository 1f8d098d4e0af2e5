#include "render/media/manifest.hpp"

#include <utility>

namespace softik::media {

void Manifest::add(std::string path, FileKind kind) { files_.push_back({std::move(path), kind}); }

std::vector<std::string> Manifest::paths(FileKind kind) const {
  std::vector<std::string> out;
  for (const OutputFile& f : files_)
    if (f.kind == kind) out.push_back(f.path);
  return out;
}

std::string Manifest::first(FileKind kind) const {
  for (const OutputFile& f : files_)
    if (f.kind == kind) return f.path;
  return {};
}

std::string Manifest::folder(FileKind kind) const {
  const std::string path = first(kind);
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

}  // namespace softik::media

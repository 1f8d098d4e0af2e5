#include "render/media/file_writer.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

namespace softik::media {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned long> temporary_counter{0};
}  // namespace

Status write_file_atomic(const fs::path& file, std::string_view text) {
  // A name no other thread or process uses: pid and a per-process counter.
  const fs::path tmp = file.string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                       std::to_string(temporary_counter.fetch_add(1));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return runtime_error(file.string() + ": cannot write");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) {
      out.close();
      std::error_code ignored;
      fs::remove(tmp, ignored);
      return runtime_error(file.string() + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return runtime_error(file.string() + ": cannot rename into place: " + ec.message());
  }
  return Status::success();
}

Status write_file_atomic(const fs::path& file, std::span<const std::uint8_t> bytes) {
  return write_file_atomic(
      file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace softik::media

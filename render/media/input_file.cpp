// Guarded reading of input files: regular files only, bounded size.
#include "render/media/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace softik::media {
namespace {

// What a non-regular file is, for messages.
const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

Error refuse(const std::filesystem::path& file, const std::string& what, const InputKind& kind) {
  return invalid_input(file.string() + ": " + what + " (expected " + std::string(kind.expected) +
                       ")");
}

// Closes the descriptor on every path out of read_input_file.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string describe_bytes(std::uint64_t bytes) {
  if (bytes >= (std::uint64_t{1} << 20) && bytes % (std::uint64_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (std::uint64_t{1} << 10) && bytes % (std::uint64_t{1} << 10) == 0)
    return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

Result<std::string> read_input_file(const std::filesystem::path& file, std::uint64_t max_bytes,
                                    const InputKind& kind) {
  const std::string name(kind.name);
  // The type first (stat follows symbolic links), so that a FIFO or device is never opened.
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) return refuse(file, name + " not found", kind);
    return refuse(file, "cannot read the " + name + ": " + std::strerror(errno), kind);
  }
  if (!S_ISREG(st.st_mode))
    return refuse(file, std::string("is ") + file_type_name(st.st_mode) + ", not a regular file",
                  kind);
  // O_NONBLOCK: should the path have been swapped for a FIFO since stat(), open() does not wait.
  FileDescriptor f{::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (f.fd < 0) return refuse(file, "cannot read the " + name + ": " + std::strerror(errno), kind);
  if (::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode))
    return refuse(file, std::string("is ") + file_type_name(st.st_mode) + ", not a regular file",
                  kind);
  const auto too_big = [&](std::uint64_t size) {
    return refuse(file,
                  "is " + std::to_string(size) + " bytes, over the " + describe_bytes(max_bytes) +
                      " limit of a " + name,
                  kind);
  };
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    return too_big(static_cast<std::uint64_t>(st.st_size));
  // Read at most max_bytes + 1 bytes: a file that grows while being read is still bounded.
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t used = 0;
  for (;;) {
    if (used == text.size()) {
      if (text.size() > max_bytes) return too_big(text.size());
      text.resize(std::min<std::uint64_t>(max_bytes + 1, 2 * text.size() + 4096));
    }
    const ssize_t got = ::read(f.fd, text.data() + used, text.size() - used);
    if (got < 0) {
      if (errno == EINTR) continue;
      return refuse(file, "cannot read the " + name + ": " + std::strerror(errno), kind);
    }
    if (got == 0) break;
    used += static_cast<std::size_t>(got);
  }
  if (used > max_bytes) return too_big(used);
  text.resize(used);
  return text;
}

std::string_view strip_utf8_bom(std::string_view text) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);
  return text;
}

}  // namespace softik::media

#include "cubist/engine/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "cubist/engine/error.h"

namespace cubist {
namespace {

[[noreturn]] void failWrite(const std::filesystem::path& path, const char* what, int error) {
  throw InputError(path.string() + ": cannot " + what + " (" + std::strerror(error) +
                   "); check that the folder exists and is writable");
}

// Writes `bytes` to `fd` and flushes them to disk; returns 0 or the errno of the failure.
int writeAndSync(int fd, std::span<const uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    done += static_cast<std::size_t>(n);
  }
  return ::fsync(fd) == 0 ? 0 : errno;
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
  // Beside the target, so that the rename stays within one filesystem and is atomic.
  const std::filesystem::path temporary =
      path.string() + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) failWrite(path, "create a temporary file to write", errno);
  int error = writeAndSync(fd, bytes);
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    failWrite(path, "write the file", error);
  }
  // Make the rename itself durable. The file is already complete at `path`, so a
  // filesystem that cannot sync folders is no reason to fail.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);
    ::close(dir);
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view text) {
  writeFileAtomically(
      path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace cubist

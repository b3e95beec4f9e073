// SPDX-License-Identifier: MIT
#include "coupling/base/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace ratchet {

namespace {
[[noreturn]] void fail(const std::string& what, const std::string& tmp, int error) {
  ::unlink(tmp.c_str()); // no half-written temporary stays behind
  throw std::runtime_error("cannot write " + what + ": " + std::strerror(error));
}
} // namespace

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, tmp, errno);
  // POSIX calls, not a stream: a full disk or a file-size limit (EFBIG) must be seen here, with
  // its reason, and not be lost in a buffered close.
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail(path, tmp, error);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail(path, tmp, errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(path + " (rename)", tmp, errno);
}

} // namespace ratchet

#include "geometry/util/file_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "geometry/util/input_error.h"

namespace twoview {
namespace {

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

bool IsRegularFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string ReadFileBytes(const std::string& path, const std::string& what_in, size_t max_bytes) {
  const std::string what = what_in.empty() ? path : what_in;
  if (path.empty()) throw InputError(what.empty() ? "input" : what, "no file name given");
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is rejected below).
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (f.fd < 0) {
    const int e = errno;
    if (e == ENOENT) throw InputError(what, "cannot be opened (no such file)");
    throw InputError(what, std::string("cannot open (") + std::strerror(e) + ")");
  }
  struct stat st;
  if (::fstat(f.fd, &st) != 0)
    throw InputError(what, std::string("cannot stat (") + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw InputError(what, "is a folder, not a file");
  if (!S_ISREG(st.st_mode)) throw InputError(what, "is not a regular file");
  const size_t size = static_cast<size_t>(st.st_size);
  if (size > max_bytes)
    throw InputError(what, "file of " + std::to_string(size) + " bytes exceeds the limit of " +
                               std::to_string(max_bytes) + " bytes");
  std::string bytes(size, '\0');
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(f.fd, &bytes[done], size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(what, std::string("read error (") + std::strerror(errno) + ")");
    if (n == 0) break;  // the file shrank while we read it
    done += static_cast<size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

}  // namespace twoview

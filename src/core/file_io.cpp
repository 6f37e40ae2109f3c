#include "core/file_io.h"

#include "core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace topomatch {
namespace {

[[noreturn]] void io_fail(const std::string& what, const std::string& path) {
  fail(ErrorCode::kIo, what + " " + path + ": " + std::strerror(errno));
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  int release() {
    const int f = fd_;
    fd_ = -1;
    return f;
  }

 private:
  int fd_;
};

}  // namespace

std::vector<uint8_t> read_whole_file(const std::string& path, uint64_t max_bytes) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) io_fail("cannot open", path);
  struct stat st;
  if (::fstat(fd.get(), &st) != 0) io_fail("cannot stat", path);
  if (!S_ISREG(st.st_mode)) fail(ErrorCode::kIo, "not a regular file: " + path);
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    fail(ErrorCode::kLimitExceeded, path + " is " + std::to_string(st.st_size) + " bytes, above the limit");
  std::vector<uint8_t> data(static_cast<size_t>(st.st_size));
  size_t got = 0;
  while (got < data.size()) {
    const ssize_t r = ::read(fd.get(), data.data() + got, data.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) io_fail("cannot read", path);
    if (r == 0) break;  // the file shrank while we read it
    got += static_cast<size_t>(r);
  }
  data.resize(got);
  return data;
}

void write_file_atomically(const std::string& path, const void* data, size_t size) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) io_fail("cannot create", tmp);
    const auto* p = static_cast<const uint8_t*>(data);
    size_t done = 0;
    while (done < size) {
      const ssize_t w = ::write(fd.get(), p + done, size - done);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        const int saved = errno;
        ::unlink(tmp.c_str());
        errno = saved;
        io_fail("cannot write", tmp);
      }
      done += static_cast<size_t>(w);
    }
    if (::fsync(fd.get()) != 0 || ::close(fd.release()) != 0) {
      const int saved = errno;
      ::unlink(tmp.c_str());
      errno = saved;
      io_fail("cannot sync", tmp);
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    io_fail("cannot rename onto", path);
  }
  // Make the rename itself durable.
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  Fd dfd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dfd.get() >= 0) ::fsync(dfd.get());
}

}  // namespace topomatch

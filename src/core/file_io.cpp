#include "core/file_io.h"

#include "core/error.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>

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

MappedFile::MappedFile(const std::string& path, uint64_t max_bytes) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) io_fail("cannot open", path);
  struct stat st;
  if (::fstat(fd.get(), &st) != 0) io_fail("cannot stat", path);
  if (!S_ISREG(st.st_mode)) fail(ErrorCode::kIo, "not a regular file: " + path);
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    fail(ErrorCode::kLimitExceeded, path + " is " + std::to_string(st.st_size) + " bytes, above the limit");
  size_ = static_cast<size_t>(st.st_size);
  if (size_ == 0) return;
  void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd.get(), 0);
  if (p == MAP_FAILED) io_fail("cannot map", path);
  data_ = static_cast<const uint8_t*>(p);
  mapped_ = true;
}

MappedFile::~MappedFile() {
  if (mapped_) ::munmap(const_cast<uint8_t*>(data_), size_);
}

AtomicFileWriter::AtomicFileWriter(const std::string& path)
    : path_(path), tmp_(path + ".tmp." + std::to_string(::getpid())) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) io_fail("cannot create", tmp_);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::write(const void* data, size_t size) {
  if (fd_ < 0) fail(ErrorCode::kInternal, "write after commit: " + tmp_);
  const auto* p = static_cast<const uint8_t*>(data);
  size_t done = 0;
  while (done < size) {
    const ssize_t w = ::write(fd_, p + done, size - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) io_fail("cannot write", tmp_);  // the destructor removes the temporary
    done += static_cast<size_t>(w);
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) fail(ErrorCode::kInternal, "commit twice: " + tmp_);
  if (::fsync(fd_) != 0) io_fail("cannot sync", tmp_);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(tmp_.c_str());
    errno = saved;
    io_fail("cannot close", tmp_);
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp_.c_str());
    errno = saved;
    io_fail("cannot rename onto", path_);
  }
  // Make the rename itself durable.
  const size_t slash = path_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path_.substr(0, slash));
  Fd dfd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dfd.get() >= 0) ::fsync(dfd.get());
}

void write_file_atomically(const std::string& path, const void* data, size_t size) {
  AtomicFileWriter out(path);
  out.write(data, size);
  out.commit();
}

}  // namespace topomatch

// Whole-file reads and crash-safe writes for saved data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace topomatch {

// Throws Error(kIo) naming the path and the system's reason; kLimitExceeded above max_bytes.
std::vector<uint8_t> read_whole_file(const std::string& path, uint64_t max_bytes = 1ull << 32);

// A read-only view of a whole file, mapped and pre-faulted in one call (MAP_POPULATE), so large
// saved data is parsed in place without a copy. Throws like read_whole_file.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path, uint64_t max_bytes = 1ull << 40);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }

 private:
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
  bool mapped_ = false;
};

// A file written in pieces and published atomically: write() appends to "<path>.tmp.<pid>";
// commit() fsyncs it, renames it over path and fsyncs the folder, so a crash leaves either the
// old file or the new one. Destroyed without commit(), the temporary is removed. Throws Error(kIo).
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void write(const void* data, size_t size);
  void commit();

 private:
  std::string path_, tmp_;
  int fd_ = -1;
};

// Writes to "<path>.tmp.<pid>", fsyncs it, renames it over path and fsyncs the folder, so a crash
// leaves either the old file or the new one, never a half-written one. Throws Error(kIo).
void write_file_atomically(const std::string& path, const void* data, size_t size);

}  // namespace topomatch

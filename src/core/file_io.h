// Whole-file reads and crash-safe writes for saved data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace topomatch {

// Throws Error(kIo) naming the path and the system's reason; kLimitExceeded above max_bytes.
std::vector<uint8_t> read_whole_file(const std::string& path, uint64_t max_bytes = 1ull << 32);

// Writes to "<path>.tmp.<pid>", fsyncs it, renames it over path and fsyncs the folder, so a crash
// leaves either the old file or the new one, never a half-written one. Throws Error(kIo).
void write_file_atomically(const std::string& path, const void* data, size_t size);

}  // namespace topomatch

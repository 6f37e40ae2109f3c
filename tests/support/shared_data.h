// Where the real evaluation sets are: $TOPOMATCH_DATA_DIR (scripts/test.sh unpacks
// ../shared/data there). Tests that need them skip with a message when they are absent.
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace topomatch::testing {

struct LabelledMesh {
  std::string path;   // absolute
  std::string label;
};

inline std::string shared_data_dir() {
  const char* env = std::getenv("TOPOMATCH_DATA_DIR");
  return env ? env : "";
}

// Rows of DIR/<set>/labels.csv; empty when the set is not there.
inline std::vector<LabelledMesh> labelled_set(const std::string& set) {
  std::vector<LabelledMesh> rows;
  const std::string dir = shared_data_dir();
  if (dir.empty()) return rows;
  std::ifstream in(dir + "/" + set + "/labels.csv");
  if (!in) return rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t comma = line.find(',');
    if (comma == std::string::npos) continue;
    rows.push_back({dir + "/" + set + "/" + line.substr(0, comma), line.substr(comma + 1)});
  }
  return rows;
}

}  // namespace topomatch::testing

// Signatures of one kind (BDLA unless asked; the kind's default options otherwise) of the real
// meshes of an evaluation set, every stride-th row of its labels.csv. Described once per build: saved under
// $TOPOMATCH_DATA_CACHE/signatures (ctest sets it to the build's data folder) and read back by later test processes;
// empty when the set is absent.
#pragma once

#include "core/error.h"
#include "core/file_io.h"
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "shared_data.h"
#include "kinds/describe.h"
#include "kinds/signature_io.h"

#include <sys/stat.h>
#include <cstdlib>
#include <string>
#include <vector>

namespace topomatch::testing {

struct LabelledSignature {
  std::string path;
  std::string label;
  Signature signature;
};

inline std::vector<LabelledSignature> real_signatures(const std::string& set, size_t stride,
                                                      SignatureKind kind = SignatureKind::kBdla) {
  std::vector<LabelledSignature> out;
  const char* cache_env = std::getenv("TOPOMATCH_DATA_CACHE");
  std::string cache;
  if (cache_env && *cache_env) {
    cache = std::string(cache_env) + "/signatures";
    ::mkdir(cache_env, 0755);
    ::mkdir(cache.c_str(), 0755);
    cache += "/" + set;
    ::mkdir(cache.c_str(), 0755);
    if (kind != SignatureKind::kBdla) {
      cache += "/kind" + std::to_string(static_cast<uint32_t>(kind));
      ::mkdir(cache.c_str(), 0755);
    }
  }
  const auto rows = labelled_set(set);
  for (size_t i = 0; i < rows.size(); i += stride) {
    const std::string name = rows[i].path.substr(rows[i].path.find_last_of('/') + 1);
    const std::string cached = cache.empty() ? "" : cache + "/" + name + ".tms";
    Signature s;
    bool have = false;
    if (!cached.empty()) {
      try {
        const std::vector<uint8_t> bytes = read_whole_file(cached);
        s = deserialize_signature(bytes.data(), bytes.size());
        have = s.kind() == kind;
      } catch (const Error&) {
      }
    }
    if (!have) {
      DescribeOptions options;
      options.kind = kind;
      s = describe_mesh(repair_mesh(read_mesh_file(rows[i].path, MeshFormat::kAuto)).mesh, options);
      if (!cached.empty()) {
        const std::string bytes = serialize_signature(s);
        write_file_atomically(cached, bytes.data(), bytes.size());
      }
    }
    out.push_back({rows[i].path, rows[i].label, std::move(s)});
  }
  return out;
}

}  // namespace topomatch::testing

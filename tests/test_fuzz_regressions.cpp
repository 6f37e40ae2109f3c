// Every crash reproducer the fuzzers found, kept under tests/fuzz_regressions/<target>/, replayed
// through the same checks as its fuzz target (fuzz/fuzz_targets.h) in the normal suite: each
// must now fail cleanly or load consistently.
#include "../fuzz/fuzz_targets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path regressions_dir() {
  return fs::path(__FILE__).parent_path() / "fuzz_regressions";
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(FuzzRegressions, every_kept_reproducer_passes_its_target_checks) {
  const fs::path dir = regressions_dir();
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  size_t replayed = 0;
  for (const fs::directory_entry& target : fs::directory_iterator(dir)) {
    if (!target.is_directory()) continue;
    for (const fs::directory_entry& file : fs::directory_iterator(target.path())) {
      const std::string bytes = read_all(file.path());
      const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
      bool known = false;
      EXPECT_NO_THROW(known = topomatch_fuzz::run(target.path().filename().string(), data, bytes.size()))
          << file.path();
      EXPECT_TRUE(known) << "no fuzz target is named " << target.path().filename();
      ++replayed;
    }
  }
  // The folder is never empty: a vacuous pass would hide a lost corpus.
  EXPECT_GE(replayed, 1u);
  std::printf("%zu reproducers replayed\n", replayed);
}

// A folder name without a target, and a violation, are reported, not passed over.
TEST(FuzzRegressions, unknown_targets_and_violations_are_reported) {
  EXPECT_FALSE(topomatch_fuzz::run("no-such-target", nullptr, 0));
  EXPECT_THROW(topomatch_fuzz::bug("a test", TM_OK), topomatch_fuzz::PropertyViolation);
}

}  // namespace

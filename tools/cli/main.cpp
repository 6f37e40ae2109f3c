// topomatch: the command-line tool. Meshes and signatures go through the public C ABI, as any
// host's would; the retrieval evaluation and its plots use tools/eval (topomatch_eval). One file
// per command (commands.h lists them); every command takes --json (cli_common.h: JSON on stdout,
// errors as JSON on stderr).
#include "commands.h"

#include <cstdio>
#include <cstring>
#include <string>

namespace {

const char* kUsage =
    "usage: topomatch COMMAND [ARGS]\n"
    "\n"
    "commands:\n"
    "  info MESH...       load and repair meshes; print statistics, what repair changed and a\n"
    "                     geodesic summary (diameter, distance field, surface centre)\n"
    "  generate CLASS     write a synthetic articulated creature (biped, quadruped, hand,\n"
    "                     octopus, snake, table)\n"
    "  describe MESH...   meshes to signature files (-o OUT)\n"
    "  distance A B       EMD between two signatures or meshes\n"
    "  match A B          the feature correspondence behind the distance\n"
    "  export-features M  a PLY coloured by bounded region, rings and points marked\n"
    "  eval DATASET_DIR   retrieval figures (NN, FT, ST, E, DCG) on a labelled set\n"
    "  index build|add|info  a metric index of signatures (exact k-NN by EMD), saved to a file\n"
    "  query LIB INPUT    the nearest library entries to a mesh or signature\n"
    "  demo [MESH...]     the main job: a retrieval over a generated library of creatures, or\n"
    "                     info on the given meshes\n"
    "\n"
    "topomatch COMMAND --help shows the options of a command; topomatch --version the version.\n"
    "\n"
    "--json (any command, anywhere after it): the results as JSON on stdout instead of text:\n"
    "  one object per line per input for info, describe and demo MESH... (JSON Lines), one\n"
    "  object for every other command. An error is then one object on stderr,\n"
    "  {\"error\": \"...\", \"status\": \"TM_ERROR_...\"}, with the same exit code. Strings are\n"
    "  UTF-8 (bytes of a path that are not UTF-8 become U+FFFD).\n"
    "A progress bar is drawn on stderr only when stderr is a terminal.\n"
    "\n"
    "exit codes:\n"
    "  0  success\n"
    "  1  usage error: unknown command or option, missing or malformed argument\n"
    "  2  the operation failed: an input cannot be read or is invalid, an output cannot be\n"
    "     written, the library rejected an option value (the message and status say which)\n"
    "     (several inputs: 2 if any failed; the others are still processed)\n";

using cli::json_string;
using cli::usage_error;

}  // namespace

int main(int argc, char** argv) {
  cli::json_mode() = cli::json_requested(argc, argv, 1);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    if (argc < 2) return usage_error("", kUsage);
    std::printf("%s", kUsage);
    return cli::kExitOk;
  }
  if (!std::strcmp(argv[1], "--version")) {
    if (cli::json_mode()) {
      std::printf("{\"version\":%s,\"header_version\":%u,\"library_version\":%u}\n",
                  json_string(tm_version_string()).c_str(), (unsigned)TOPOMATCH_VERSION, (unsigned)tm_version());
    } else {
      std::printf("topomatch %s\n", tm_version_string());
    }
    return cli::kExitOk;
  }
  if (tm_version() != TOPOMATCH_VERSION)
    return cli::fail(std::string("library version ") + tm_version_string() + " does not match the header",
                     TM_ERROR_VERSION_MISMATCH);
  tm_context* ctx = nullptr;
  if (const tm_status st = tm_context_create(nullptr, &ctx); st != TM_OK) return cli::fail(nullptr, st, "context");
  const std::string cmd = argv[1];
  int rc;
  if (cmd == "info") {
    rc = cli::cmd_info(ctx, argc - 2, argv + 2);
  } else if (cmd == "generate") {
    rc = cli::cmd_generate(ctx, argc - 2, argv + 2);
  } else if (cmd == "describe") {
    rc = cli::cmd_describe(ctx, argc - 2, argv + 2);
  } else if (cmd == "distance") {
    rc = cli::cmd_distance(ctx, argc - 2, argv + 2);
  } else if (cmd == "match") {
    rc = cli::cmd_match(ctx, argc - 2, argv + 2);
  } else if (cmd == "export-features") {
    rc = cli::cmd_export_features(ctx, argc - 2, argv + 2);
  } else if (cmd == "eval") {
    rc = cli::cmd_eval(ctx, argc - 2, argv + 2);
  } else if (cmd == "index") {
    rc = cli::cmd_index(ctx, argc - 2, argv + 2);
  } else if (cmd == "query") {
    rc = cli::cmd_query(ctx, argc - 2, argv + 2);
  } else if (cmd == "demo") {
    rc = cli::cmd_demo(ctx, argc - 2, argv + 2);
  } else if (cmd == "--json") {
    rc = usage_error("--json goes after the command", kUsage);
  } else {
    rc = usage_error("unknown command " + cmd, kUsage);
  }
  tm_context_destroy(ctx);
  return rc;
}

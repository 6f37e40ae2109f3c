# Sourced by scripts/fuzz.sh and scripts/fuzz_smoke.sh: the targets and the libFuzzer flags each
# runs with, so a run, a merge and the CI smoke run treat an input alike.
fuzz_targets=(obj off ply stl signature pipeline index)

# fuzz_flags TARGET: the target's flags, one per line. -timeout and -rss_limit_mb turn a hang or a
# memory blow-up into a reported failure.
fuzz_flags() {
  echo -timeout=10
  echo -rss_limit_mb=2048
  case $1 in
    obj|off|ply|stl|pipeline) echo -dict=fuzz/mesh.dict ;;
  esac
  case $1 in
    # Every binary STL of the right length is a mesh that is welded and repaired whole (about
    # 20 us a facet under the sanitizers); with the 34 KB ASCII seeds setting the length limit the
    # target ran 880 inputs/s. 4096 bytes is 81 binary facets, enough for every branch of the reader.
    stl) echo -max_len=4096 ;;
    *) echo -max_len=65536 ;;
  esac
}

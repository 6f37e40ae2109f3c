#!/usr/bin/env bash
# tests/cli/cli_json.sh TOPOMATCH: every command of the command-line tool with --json, in a folder
# whose name holds a quote, a backslash, a tab and non-ASCII letters. Each stdout must parse as
# JSON (one object, or one per line where --help says so) and give the paths back unchanged;
# stderr must stay empty on success (no progress bar off a terminal); errors must be one JSON
# object on stderr with the documented exit code (1 usage, 2 failed operation) and nothing on
# stdout. Run by ctest (cli_json).
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 TOPOMATCH" >&2; exit 2; }
tm=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
py=/usr/bin/python3
[ -x "$py" ] || py=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dir="$tmp/q\"uo\\te"$'\t'"dé ñ"
mkdir -p "$dir"
cd "$tmp"
failures=0
fail() { echo "cli_json: FAIL: $*" >&2; failures=$((failures + 1)); }

# check NAME EXPECTED_RC PYTHON_ASSERTION -- ARGS...: runs topomatch ARGS, then asserts on
# `d` (stdout parsed as one JSON object) or `lines` (stdout as JSON Lines), `err` (stderr parsed
# as one JSON object, or None when empty) and the environment's paths (os.environ).
check() {
  local name=$1 want=$2 assertion=$3
  shift 4
  local rc=0
  "$tm" "$@" >"$tmp/out" 2>"$tmp/err" || rc=$?
  if [ "$rc" != "$want" ]; then
    fail "$name: exit code $rc, expected $want; stderr: $(head -c 600 "$tmp/err")"
    return
  fi
  if ! CHECK_NAME="$name" CHECK_ASSERT="$assertion" DIR="$dir" "$py" - "$tmp/out" "$tmp/err" <<'PY'
import json, os, sys
out = open(sys.argv[1], encoding="utf-8").read()
err_text = open(sys.argv[2], encoding="utf-8").read()
lines = [json.loads(l) for l in out.splitlines() if l.strip()]
d = json.loads(out) if len(lines) == 1 else None
err = json.loads(err_text) if err_text.strip() else None
if err is not None:
    assert set(err) == {"error", "status"} and err["error"] and err["status"].startswith("TM_"), err
    assert err_text.count("\n") == 1, "stderr holds more than one line: %r" % err_text
D = os.environ["DIR"]
ok = eval(os.environ["CHECK_ASSERT"])
if not ok:
    print("assertion failed: %s\nstdout: %s\nstderr: %s" % (os.environ["CHECK_ASSERT"], out[:600], err_text[:600]))
    sys.exit(1)
PY
  then
    fail "$name"
  else
    echo "cli_json: ok: $name"
  fi
}

no_err='err is None'

check "generate" 0 "$no_err and d['path'] == D + '/hand_1.off' and d['class'] == 'hand' and d['faces'] > 1000 and d['genus'] == 0" -- \
  generate hand -o "$dir/hand_1.off" --resolution 40 --json
"$tm" generate hand -o "$dir/hand_2.off" --resolution 40 --seed 2 >/dev/null
"$tm" generate table -o "$dir/table_1.off" --resolution 40 >/dev/null
"$tm" generate table -o "$dir/table_2.off" --resolution 40 --seed 2 >/dev/null
printf 'path,class\nhand_1.off,hand\nhand_2.off,hand\ntable_1.off,table\ntable_2.off,table\n' >"$dir/labels.csv"

check "info (JSON Lines, one per mesh)" 0 "$no_err and [l['path'] for l in lines] == [D + '/hand_1.off', D + '/table_1.off'] and lines[0]['genus'] == 0" -- \
  info "$dir/hand_1.off" "$dir/table_1.off" --json
check "describe one mesh" 0 "$no_err and d['input'] == D + '/hand_1.off' and d['output'] == D + '/h1.tms' and d['method'] == 'bdla' and d['features'] > 0" -- \
  describe "$dir/hand_1.off" -o "$dir/h1.tms" --json --method bdla
check "describe: heat is the default kind" 0 "$no_err and d['method'] == 'heat' and d['features'] == 0" -- \
  describe "$dir/hand_1.off" -o "$dir/h1-heat.tms" --json
check "describe several (JSON Lines)" 0 "$no_err and len(lines) == 2 and lines[1]['output'] == D + '/sigs/table_1.tms'" -- \
  describe --json "$dir/hand_2.off" "$dir/table_1.off" -o "$dir/sigs" --method bdla
check "distance" 0 "$no_err and d['a'] == D + '/h1.tms' and d['b'] == D + '/sigs/hand_2.tms' and d['distance'] > 0" -- \
  distance "$dir/h1.tms" "$dir/sigs/hand_2.tms" --json
check "match" 0 "$no_err and d['distance'] > 0 and len(d['flow']) > 0 and abs(sum(f['mass'] for f in d['flow']) - 1) < 1e-6" -- \
  match --json "$dir/h1.tms" "$dir/sigs/hand_2.tms"
check "export-features" 0 "$no_err and d['output'] == D + '/f.ply' and d['points'] + d['rings'] == len(d['features']) and d['regions'] > 1 and os.path.getsize(D + '/f.ply') > 0" -- \
  export-features "$dir/hand_1.off" -o "$dir/f.ply" --json
check "eval" 0 "$no_err and d['dataset'] == D and d['models'] == 4 and 0 <= d['nn'] <= 1 and len(d['pr']) > 0" -- \
  eval "$dir" --json --out "$dir/eval-out"
check "eval --method heat --spectrum-weight 0 (the quantiles alone)" 0 "$no_err and d['method'] == 'heat' and d['models'] == 4 and d['nn'] == 1" -- \
  eval "$dir" --json --out "$dir/eval-heat" --method heat --spectrum-weight 0 --matrix "$dir/heat0.csv"
check "eval --spectrum-weight -1: the library's message" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'spectrum_weight' in err['error']" -- \
  eval "$dir" --json --out "$dir/eval-heat" --method heat --spectrum-weight -1
check "index build" 0 "$no_err and d == {'library': D + '/lib.tmi', 'kind': 'bdla', 'entries': 2, 'ids': [0, 1]}" -- \
  index build "$dir/h1.tms" "$dir/table_2.off" -o "$dir/lib.tmi" --json --method bdla
check "index add" 0 "$no_err and d == {'library': D + '/lib.tmi', 'added': 2, 'ids': [2, 3], 'entries': 4}" -- \
  index add "$dir/lib.tmi" "$dir/sigs" --json
check "index info" 0 "$no_err and d['path'] == D + '/lib.tmi' and d['kind'] == 'bdla' and d['entries'] == 4 and d['file_bytes'] > 0" -- \
  index info "$dir/lib.tmi" --json
check "index build of the default kind (heat) from a dataset folder" 0 "$no_err and d['kind'] == 'heat' and d['entries'] == 4" -- \
  index build "$dir" -o "$dir/heat.tmi" --json
check "index info: heat" 0 "$no_err and d['kind'] == 'heat' and d['prefilter'] == 'none' and d['heat_spectrum_weight'] > 0" -- \
  index info "$dir/heat.tmi" --json --verify
check "query a heat library: the mesh itself first, at distance 0" 0 "$no_err and d['hits'][0]['label'].endswith('hand_1.off') and d['hits'][0]['distance'] == 0 and d['hits'][1]['label'].endswith('hand_2.off')" -- \
  query "$dir/heat.tmi" "$dir/hand_1.off" -k 4 --json
check "index add: a signature of another kind is refused" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'heat' in err['error'] and 'BDLA' in err['error']" -- \
  index add "$dir/heat.tmi" "$dir/h1.tms" --json
check "index build --method mlsd: not a metric" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'not a metric' in err['error']" -- \
  index build "$dir/hand_1.off" -o "$dir/mlsd.tmi" --method mlsd --json
check "index build --method fused: filter-and-refine" 0 "$no_err and d['kind'] == 'fused' and d['entries'] == 4" -- \
  index build "$dir" -o "$dir/fused.tmi" --method fused --json
check "index info: fused is not exact" 0 "$no_err and d['kind'] == 'fused' and d['exact'] is False" -- \
  index info "$dir/fused.tmi" --json --verify
check "query a fused library: the mesh itself first, not exact" 0 "$no_err and d['exact'] is False and d['hits'][0]['label'].endswith('hand_1.off') and d['hits'][0]['distance'] == 0" -- \
  query "$dir/fused.tmi" "$dir/hand_1.off" -k 3 --json
check "query --radius on a fused library: refused" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'k-nearest' in err['error']" -- \
  query "$dir/fused.tmi" "$dir/hand_1.off" --radius 1 --json
check "query" 0 "$no_err and d['query'] == D + '/hand_1.off' and d['hits'][0]['label'] == D + '/h1.tms' and d['hits'][0]['distance'] < 1e-9" -- \
  query "$dir/lib.tmi" "$dir/hand_1.off" -k 3 --json
check "demo MESH (as info)" 0 "$no_err and lines[0]['path'] == D + '/table_1.off'" -- \
  demo "$dir/table_1.off" --json
check "demo" 0 "$no_err and d['library']['models'] == 36 and len(d['queries']) == 6 and all(len(q['nearest']) == 5 for q in d['queries']) and 0 <= d['nearest_in_class'] <= 6 and d['kind'] == 'heat' and 0 < d['exact_evaluations'] <= 6 * 36" -- \
  demo --json
check "--version" 0 "$no_err and d['header_version'] == d['library_version']" -- --version --json

# A path that is not UTF-8 (byte 0xff) still gives parseable JSON, the byte as U+FFFD.
bad=$'\xff'
check "non-UTF-8 path" 0 "$no_err and d['path'] == D + '/t\ufffd.off'" -- \
  generate table -o "$dir/t$bad.off" --resolution 40 --json

# Errors: one JSON object on stderr, nothing on stdout, the documented exit codes.
check "missing input: exit 2, TM_ERROR_IO" 2 "not out and err['status'] == 'TM_ERROR_IO' and D + '/none.off' in err['error']" -- \
  describe "$dir/none.off" -o "$dir/none.tms" --json
check "corrupt library: exit 2" 2 "not out and err['status'] in ('TM_ERROR_CORRUPT_DATA', 'TM_ERROR_TRUNCATED', 'TM_ERROR_MALFORMED', 'TM_ERROR_VERSION_MISMATCH')" -- \
  index info "$dir/labels.csv" --json
check "unknown option: exit 1" 1 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and '--frobnicate' in err['error']" -- \
  info "$dir/hand_1.off" --frobnicate --json
# A number option's value must be a whole number: not read as 0 (strtoul's reading of "abc").
check "describe --spectrum abc: exit 1" 1 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and \"--spectrum needs a number, not 'abc'\" in err['error']" -- \
  describe "$dir/hand_1.off" -o "$dir/x.tms" --method heat --spectrum abc --json
check "eval --spectrum-weight 0.5x: exit 1" 1 "not out and '--spectrum-weight' in err['error']" -- \
  eval "$dir" --method heat --spectrum-weight 0.5x --json
check "generate --seed -3: exit 1" 1 "not out and '--seed' in err['error']" -- \
  generate hand -o "$dir/neg.off" --seed -3 --json
check "query -k 5k: exit 1" 1 "not out and '-k' in err['error']" -- \
  query "$dir/lib.tmi" "$dir/h1.tms" -k 5k --json
check "describe --spectrum 0: the format version 1 descriptor" 0 "$no_err and d['method'] == 'heat' and open(D + '/h1.v1.tms', 'rb').read()[4] == 1" -- \
  describe "$dir/hand_1.off" -o "$dir/h1.v1.tms" --method heat --spectrum 0 --json
check "describe --heat-times 4 --heat-quantiles 5 --spectrum 12: the heat link reaches the file" 0 "$no_err and d['method'] == 'heat' and __import__('struct').unpack_from('<IIII', open(D + '/h1.link.tms', 'rb').read(), 8)[:3] == (7, 5, 4) and __import__('struct').unpack_from('<I', open(D + '/h1.link.tms', 'rb').read(), 24)[0] == 12" -- \
  describe "$dir/hand_1.off" -o "$dir/h1.link.tms" --heat-times 4 --heat-quantiles 5 --spectrum 12 --json
check "describe --heat-times 0: the library's message, exit 2" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'times must be in [1, 64]' in err['error']" -- \
  describe "$dir/hand_1.off" -o "$dir/x.tms" --heat-times 0 --json
check "describe --spectrum 60 (not below the 60 eigenpairs): exit 2" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'heat_spectrum' in err['error']" -- \
  describe "$dir/hand_1.off" -o "$dir/x.tms" --method heat --spectrum 60 --json
check "missing argument: exit 1" 1 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT'" -- \
  generate hand --json
check "unknown command: exit 1" 1 "not out and 'frobnicate' in err['error']" -- \
  frobnicate --json
check "library rejects a value: exit 2" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'seed_count' in err['error']" -- \
  describe "$dir/hand_1.off" -o "$dir/x.tms" --seeds 1 --json
"$tm" describe "$dir/hand_1.off" -o "$dir/d2.tms" --method d2 >/dev/null
check "match of D2 signatures: the library's message" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'D2' in err['error']" -- \
  match "$dir/d2.tms" "$dir/d2.tms" --json
check "describe --method heat" 0 "$no_err and d['method'] == 'heat' and d['features'] == 0" -- \
  describe "$dir/hand_1.off" -o "$dir/h1.heat.tms" --method heat --json
"$tm" describe "$dir/hand_2.off" -o "$dir/h2.heat.tms" --method heat >/dev/null
check "distance of heat signatures" 0 "$no_err and d['distance'] > 0" -- \
  distance "$dir/h1.heat.tms" "$dir/h2.heat.tms" --json
check "match of heat signatures: the library's message" 2 "not out and err['status'] == 'TM_ERROR_INVALID_ARGUMENT' and 'heat' in err['error']" -- \
  match "$dir/h1.heat.tms" "$dir/h2.heat.tms" --json
# Several inputs, one bad: the good one is still described, exit 2, one error line.
check "one bad input among several" 2 "len(lines) == 1 and lines[0]['input'] == D + '/hand_1.off' and err['status'] == 'TM_ERROR_IO'" -- \
  describe "$dir/hand_1.off" "$dir/none.off" -o "$dir/mixed" --json
# Without --json the same error is one readable line.
rc=0
"$tm" describe "$dir/none.off" -o "$dir/none.tms" >"$tmp/out" 2>"$tmp/err" || rc=$?
[ "$rc" = 2 ] && [ "$(wc -l <"$tmp/err")" = 1 ] && grep -q '^topomatch: .*none.off.*(TM_ERROR_IO)$' "$tmp/err" \
  || fail "text error: rc $rc, stderr $(cat "$tmp/err")"
# On a terminal (a pseudo-terminal from util-linux's script) the progress bar is drawn.
if command -v script >/dev/null; then
  cp "$dir/hand_1.off" "$tmp/pty.off"
  script -qec "'$tm' describe '$tmp/pty.off' '$tmp/pty.off' -o '$tmp/pty'" /dev/null >"$tmp/pty.log" 2>&1 || true
  grep -q '\[##############################\] 2/2' "$tmp/pty.log" || fail "no progress bar on a terminal: $(head -c 300 "$tmp/pty.log")"
else
  echo "cli_json: script(1) not found; the terminal side of the progress bar is not checked"
fi
# The exit codes are documented in --help.
help_text=$("$tm" --help)
grep -q "exit codes:" <<<"$help_text" || fail "--help does not document the exit codes"

# An option's value is not an option: "-o --json" writes a file named --json, and the output stays
# text (the scan for --json skips the values of options that take one).
rc=0
"$tm" describe "$dir/hand_1.off" -o --json >"$tmp/out" 2>"$tmp/err" || rc=$?
if [ "$rc" -ne 0 ] || [ ! -s "$tmp/--json" ] || grep -q '^{' "$tmp/out" || [ ! -s "$tmp/out" ]; then
  fail "-o --json: exit code $rc, stdout $(head -c 200 "$tmp/out"), stderr $(head -c 200 "$tmp/err")"
else
  echo "cli_json: ok: -o --json names the output file"
fi

# labels.csv read by its header: a third column (a pose) stays out of the class, columns may come in
# any order and fields may be quoted; a short line is an error that names it, not a skipped model.
posed="$dir/posed"
mkdir -p "$posed"
cp "$dir/hand_1.off" "$dir/hand_2.off" "$dir/table_1.off" "$dir/table_2.off" "$posed/"
printf 'pose,class,file\n1,hand,hand_1.off\n2,hand,"hand_2.off"\n1,"table",table_1.off\n2,table,table_2.off\n' >"$posed/labels.csv"
check "eval: labels.csv with a third column" 0 "$no_err and d['models'] == 4 and d['nn'] == 1 and d['ft'] == 1" -- \
  eval "$posed" --json --out "$posed/eval-out"
check "index build: labels.csv with a third column" 0 "$no_err and d['entries'] == 4" -- \
  index build "$posed" -o "$posed/lib.tmi" --json
printf 'file,class\nhand_1.off,hand\nhand_2.off\n' >"$posed/labels.csv"
check "eval: a line without its class is an error naming the line" 2 "not out and 'labels.csv:3' in err['error']" -- \
  eval "$posed" --json --out "$posed/eval-out"

if [ "$failures" -ne 0 ]; then
  echo "cli_json: $failures check(s) failed" >&2
  exit 1
fi
echo "cli_json: all passed"

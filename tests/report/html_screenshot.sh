#!/usr/bin/env bash
# tests/report/html_screenshot.sh TOPOMATCH: the HTML pages of `query --html` and `eval --html`
# opened in headless Chromium (Debian's chromium; scripts/setup.sh --tests installs it), each
# screenshot checked with Python's standard library (zlib + struct decode the PNG) for the
# thumbnails: connected patches of the rasterizer's mesh shade (its base colour under Lambert
# light, a chromaticity nothing else on the page has), each no larger than one thumbnail, at least
# as many as the page shows in the window, and the matched regions' first two palette colours.
#
#   html_screenshot.sh TOPOMATCH        generates creatures, an index and both pages, checks them
#   html_screenshot.sh --page PAGE N    checks an existing page for at least N thumbnails; e.g. the
#                                       page tests/test_html_report.cpp writes (10 thumbnails):
#       TOPOMATCH_REPORT_PAGE=/tmp/p.html topomatch_tests --gtest_filter='HtmlReport.writes_a_page*'
#       html_screenshot.sh --page /tmp/p.html 10
# Exit 0 when every check passes, 1 on a failed check, 77 (ctest's skip) without chromium.
set -euo pipefail
py=/usr/bin/python3
[ -x "$py" ] || py=python3
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "html_screenshot: SKIP: no chromium (apt-get install chromium, or scripts/setup.sh --tests)" >&2
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

# shot PAGE OUT.png: a 1200 x 900 screenshot at one device pixel per CSS pixel. --no-sandbox: CI
# runs as root; a profile of its own so that runs in parallel do not share one.
shot() {
  local page=$1 out=$2
  rm -f "$out"
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars \
    --no-first-run --force-device-scale-factor=1 --user-data-dir="$tmp/profile" \
    --window-size=1200,900 --screenshot="$out" "file://$page" >"$tmp/chromium.log" 2>&1 || true
  if [ ! -s "$out" ]; then
    echo "html_screenshot: chromium wrote no screenshot of $page:" >&2
    tail -5 "$tmp/chromium.log" >&2
    return 1
  fi
}

# check NAME SCREENSHOT MIN_THUMBNAILS MAX_THUMBNAILS REGIONS(0/1)
check() {
  local name=$1
  if "$py" - "$2" "$3" "$4" "$5" <<'PY'; then
import struct, sys, zlib

path, least, most, regions = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4] == "1"
data = open(path, "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat = 8, b""
while pos < len(data):
    n, = struct.unpack(">I", data[pos:pos + 4])
    t = data[pos + 4:pos + 8]
    if t == b"IHDR":
        w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", data[pos + 8:pos + 21])
    elif t == b"IDAT":
        idat += data[pos + 8:pos + 8 + n]
    pos += 12 + n
assert depth == 8 and interlace == 0 and ctype in (2, 6), (depth, ctype, interlace)
bpp = 3 if ctype == 2 else 4
raw, stride = zlib.decompress(idat), w * bpp
rows, prev = [], bytearray(stride)
for y in range(h):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    if f == 2:
        line = bytearray((a + b) & 255 for a, b in zip(line, prev))
    elif f in (1, 3, 4):
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], (prev[i - bpp] if i >= bpp else 0)
            if f == 1: p = a
            elif f == 3: p = (a + b) >> 1
            else:
                q = a + b - c
                pa, pb, pc = abs(q - a), abs(q - b), abs(q - c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            line[i] = (line[i] + p) & 255
    elif f != 0:
        raise ValueError("filter %d" % f)
    rows.append(line)
    prev = line

def chroma(r, g, b):
    s = r + g + b
    return (r / s, g / s) if s else (0, 0)

# The mesh shade: RasterizeOptions::base_colour (176, 190, 214) times any light; region colours
# 0 and 1 of the palette (31, 119, 180) and (255, 127, 14). Edges blended with the white of the
# thumbnail drift towards grey and are left out, as is everything else on the page.
shade, blue, orange = chroma(176, 190, 214), chroma(31, 119, 180), chroma(255, 127, 14)
cell = 8
cw, ch = (w + cell - 1) // cell, (h + cell - 1) // cell
count = [0] * (cw * ch)
seen_blue = seen_orange = 0
for y in range(h):
    line = rows[y]
    for x in range(w):
        r, g, b = line[x * bpp], line[x * bpp + 1], line[x * bpp + 2]
        if r + g + b < 90:
            continue
        cr, cg = chroma(r, g, b)
        if abs(cr - shade[0]) < 0.012 and abs(cg - shade[1]) < 0.012:
            count[(y // cell) * cw + x // cell] += 1
        elif abs(cr - blue[0]) < 0.03 and abs(cg - blue[1]) < 0.03:
            seen_blue += 1
        elif abs(cr - orange[0]) < 0.03 and abs(cg - orange[1]) < 0.03:
            seen_orange += 1

# Thumbnails: 8-connected patches of cells holding the shade (the gaps between two thumbnails'
# meshes are far wider than a cell).
marked = [c >= 3 for c in count]
label = [0] * len(marked)
patches = []
for start in range(len(marked)):
    if not marked[start] or label[start]:
        continue
    label[start] = len(patches) + 1
    stack, pixels, x0, y0, x1, y1 = [start], 0, cw, ch, -1, -1
    while stack:
        k = stack.pop()
        cx, cy = k % cw, k // cw
        pixels += count[k]
        x0, y0, x1, y1 = min(x0, cx), min(y0, cy), max(x1, cx), max(y1, cy)
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                nx, ny = cx + dx, cy + dy
                if 0 <= nx < cw and 0 <= ny < ch and marked[ny * cw + nx] and not label[ny * cw + nx]:
                    label[ny * cw + nx] = label[start]
                    stack.append(ny * cw + nx)
    patches.append((pixels, (x1 - x0 + 1) * cell, (y1 - y0 + 1) * cell, x0 * cell, y0 * cell))
thumbs = [p for p in patches if p[0] >= 300]
problems = []
for pixels, pw, ph, px, py in thumbs:
    if pw > 176 or ph > 176:
        problems.append("a patch of %dx%d at %d,%d is larger than a thumbnail" % (pw, ph, px, py))
if not least <= len(thumbs) <= most:
    problems.append("%d thumbnails seen, expected %d to %d" % (len(thumbs), least, most))
if regions and (seen_blue < 100 or seen_orange < 100):
    problems.append("matched regions: %d pixels of region colour 0, %d of colour 1 (expected 100 each)"
                    % (seen_blue, seen_orange))
print("%d thumbnails (%s shaded pixels), region colours 0/1: %d/%d pixels"
      % (len(thumbs), "/".join(str(p[0]) for p in thumbs), seen_blue, seen_orange))
if problems:
    print("; ".join(problems))
    sys.exit(1)
PY
    echo "html_screenshot: ok: $name"
  else
    echo "html_screenshot: FAIL: $name" >&2
    failures=$((failures + 1))
  fi
}

# look NAME PAGE MIN MAX REGIONS: shot, then check.
look() {
  if shot "$2" "$tmp/shot.png"; then
    check "$1" "$tmp/shot.png" "$3" "$4" "$5"
  else
    echo "html_screenshot: FAIL: $1" >&2
    failures=$((failures + 1))
  fi
}

if [ "${1:-}" = "--page" ]; then
  [ $# -eq 3 ] || { echo "usage: $0 --page PAGE.html MIN_THUMBNAILS" >&2; exit 2; }
  page=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
  look "$2" "$page" "$3" 1000 0
  exit $((failures > 0))
fi
[ $# -eq 1 ] || { echo "usage: $0 TOPOMATCH | --page PAGE.html MIN_THUMBNAILS" >&2; exit 2; }
tm=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
cd "$tmp"
mkdir set
echo "file,class" >set/labels.csv
for c in biped quadruped octopus hand; do
  for s in 1 2; do
    "$tm" generate "$c" -o "set/${c}_$s.off" --resolution 40 --seed "$s" >/dev/null
    echo "${c}_$s.off,$c" >>set/labels.csv
  done
done
"$tm" index build set -o lib.tmi --method bdla >/dev/null

# query: the query and its 5 hits in one row, every hit with its matched regions.
"$tm" query lib.tmi set/biped_1.off -k 5 --html "$tmp/query.html" >/dev/null
if grep -q -e 'http://' -e 'https://' -e 'src="/' query.html; then
  echo "html_screenshot: FAIL: query.html refers to something outside itself" >&2
  failures=$((failures + 1))
fi
look "query --html" "$tmp/query.html" 6 6 1

# eval: 8 rows of a model and its 3 nearest; the window shows the first two rows whole and
# part of the third.
"$tm" eval set --method bdla --html "$tmp/eval.html" --html-hits 3 --out "$tmp/eval-out" >/dev/null
look "eval --html" "$tmp/eval.html" 8 12 1

# heat (the default kind) has no flow: thumbnails without region pictures, the page still whole.
"$tm" eval set --html "$tmp/heat.html" --html-hits 2 --out "$tmp/heat-out" >/dev/null
if grep -q 'matched regions: query' heat.html; then
  echo "html_screenshot: FAIL: heat.html shows matched regions, but heat has no flow" >&2
  failures=$((failures + 1))
fi
look "eval --html (heat)" "$tmp/heat.html" 9 18 0

echo "html_screenshot: $((3 - failures)) passed, $failures failed"
exit $((failures > 0))

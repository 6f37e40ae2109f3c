#!/usr/bin/env bash
# scripts/test_pip.sh BUILD_DIR: `pip install ./bindings/python` as a user runs it, into a fresh
# virtual environment under BUILD_DIR, then the package used from a folder outside the repository
# with neither PYTHONPATH nor TOPOMATCH_LIBRARY: it must import the installed package and the
# library bundled inside it, describe generated creatures and compare their signatures.
# - Debian's /usr/bin/python3, named explicitly (a pyenv python3 may come first in PATH): its venv
#   module and numpy are what scripts/setup.sh --tests installs; --system-site-packages lets the
#   venv see that numpy (the binding uses it when present).
# - pip keeps its build isolation: the backend (bindings/python/build_backend) needs nothing but
#   the standard library. --no-index makes anything pip would download fail the test instead, and
#   --isolated with PIP_CONFIG_FILE=/dev/null keeps this machine's pip settings (find-links) out.
# - The build compiles libtopomatch.so from this checkout in a temporary folder (pip's, every run).
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$1"
build=$(cd "$1" && pwd)
python=/usr/bin/python3
[ -x "$python" ] || { echo "test_pip: $python not found (scripts/setup.sh --tests installs python3-venv)" >&2; exit 1; }
venv="$build/pip-venv"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset PYTHONPATH TOPOMATCH_LIBRARY PYTHONHOME

echo "== pip install ./bindings/python into a fresh venv ($python, $("$python" -c 'import sys; print(sys.version.split()[0])'))"
rm -rf "$venv"
"$python" -m venv --system-site-packages "$venv"
(cd "$root" && PIP_CONFIG_FILE=/dev/null "$venv/bin/python" -m pip --isolated install --no-index \
   --disable-pip-version-check ./bindings/python)
[ ! -e "$root/bindings/python/topomatch/libtopomatch.so" ] ||
  { echo "test_pip: the build left libtopomatch.so in the source package (it would shadow TOPOMATCH_LIBRARY)" >&2; exit 1; }

echo "== import topomatch from $tmp"
(cd "$tmp" && PYTHONDONTWRITEBYTECODE=1 "$venv/bin/python" -c '
import os, sys
import topomatch, topomatch._core as core
from topomatch import _arrays
venv = os.path.realpath(sys.argv[1])
package = os.path.dirname(os.path.realpath(topomatch.__file__))
assert package.startswith(venv + os.sep), "imported %s, not the package installed in %s" % (package, venv)
library = core.lib()._name
assert library == os.path.join(package, "libtopomatch.so"), "loaded %s, not the bundled library" % library
with topomatch.Context() as ctx:
    biped1, biped2, table = (ctx.creature(c, seed=s, resolution=40).describe()
                             for c, s in (("biped", 1), ("biped", 2), ("table", 1)))
    same, poses, other = biped1.distance(biped1), biped1.distance(biped2), biped1.distance(table)
    assert same == 0 and poses == biped2.distance(biped1), (same, poses)
    assert 0 < poses < other, "two poses of a biped (%g) are not nearer than a biped and a table (%g)" % (poses, other)
print("topomatch %s (library %s) from %s, numpy %s" %
      (topomatch.__version__, topomatch.version_string(), library, "yes" if _arrays.np is not None else "no"))
print("%s signatures: biped pose 1 to pose 2 %.4f, biped to table %.4f" % (biped1.kind, poses, other))
' "$venv")
echo "== pip install: passed"

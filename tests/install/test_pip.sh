#!/usr/bin/env bash
# `pip install --no-build-isolation .` from the checkout into a venv made
# with --system-site-packages (Debian's setuptools, pybind11 and numpy; no
# network), then `import pltrack` from another folder: its tracks are the CLI's.
#   test_pip.sh SOURCE_DIR PYTHON PLTRACK
set -euo pipefail
src=$1 python=$2 cli=$3
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$python" -m venv --system-site-packages "$t/venv"
# A copy of the checkout: the build must not write into the source tree.
mkdir "$t/src"
( cd "$src" && tar --exclude='./build*' --exclude='./.git' -cf - . ) | ( cd "$t/src" && tar -xf - )
PLTRACK_PIP_JOBS=$(nproc) "$t/venv/bin/pip" install --no-build-isolation --no-deps --no-index "$t/src" >"$t/pip.log" 2>&1 ||
  { tail -30 "$t/pip.log"; fail "pip install"; }
"$cli" simulate powerline-flight --duration 1 --quiet --out "$t/f.bin"
"$cli" track "$t/f.bin" --quiet --tracks "$t/cli.csv"
cd "$t"
rm -rf "$t/src"
"$t/venv/bin/python" - "$t/f.bin" "$t/cli.csv" <<'PY' || fail "import pltrack from the venv"
import sys
import pltrack
r = pltrack.track(sys.argv[1])
rows = open(sys.argv[2]).read().splitlines()[1:]
assert len(r.tracks) == len(rows) > 10, (len(r.tracks), len(rows))
assert "site-packages" in pltrack.__file__, pltrack.__file__
print("pip: ok:", pltrack.__file__)
PY
# HDF5 through the helper process that pip put beside the module.
if "$cli" convert "$t/f.bin" "$t/f.h5" 2>/dev/null; then
  pkg=$("$t/venv/bin/python" -c 'import os, pltrack; print(os.path.dirname(pltrack.__file__))')
  "$src/tests/install/check_hdf5_helper.sh" "$pkg/pltrack-hdf5-reader" "$t/f.h5" \
    "$t/venv/bin/python" -c 'import sys, pltrack; assert len(pltrack.track(sys.argv[1]).tracks) > 10'
fi

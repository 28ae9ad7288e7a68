#!/usr/bin/env bash
# cpack: pltrack_<version>_amd64.deb with its dependencies declared;
# unpacked into a scratch root, its pltrack runs and tracks as the build's.
#   test_deb.sh BUILD_DIR
set -euo pipefail
build=$1
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
( cd "$build" && cpack -B "$t/pkg" >/dev/null )
deb=$(ls "$t"/pkg/pltrack_*_"$(dpkg --print-architecture)".deb 2>/dev/null | head -1)
[ -n "$deb" ] || fail "no pltrack_<version>_$(dpkg --print-architecture).deb in $(ls "$t/pkg")"
depends=$(dpkg-deb -f "$deb" Depends)
for d in libtbb12 libc6 libstdc; do
  echo "$depends" | grep -q "$d" || fail "Depends lacks $d: $depends"
done
contents=$(dpkg-deb -c "$deb")
grep -q "./usr/bin/pltrack$" <<<"$contents" || fail "no usr/bin/pltrack in the package"
grep -q "./usr/lib/libpltrack.so" <<<"$contents" || fail "no usr/lib/libpltrack.so in the package"
dpkg-deb -x "$deb" "$t/root"
"$t/root/usr/bin/pltrack" --version | grep -q pltrack || fail "the packaged pltrack does not run"
"$build/pltrack" simulate powerline-flight --duration 1 --quiet --out "$t/f.bin"
"$t/root/usr/bin/pltrack" track "$t/f.bin" --quiet --tracks "$t/a.csv"
"$build/pltrack" track "$t/f.bin" --quiet --tracks "$t/b.csv"
cmp "$t/a.csv" "$t/b.csv" || fail "the packaged pltrack tracks differently"
if [ -e "$build/libexec/pltrack/pltrack-hdf5-reader" ]; then
  "$build/pltrack" convert "$t/f.bin" "$t/f.h5" 2>/dev/null
  "$(dirname "$0")/check_hdf5_helper.sh" "$t/root/usr/libexec/pltrack/pltrack-hdf5-reader" "$t/f.h5" "$t/root/usr/bin/pltrack" info
fi
echo "package: ok: $(basename "$deb"), Depends: $depends"

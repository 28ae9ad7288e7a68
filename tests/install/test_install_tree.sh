#!/usr/bin/env bash
# cmake --install into a prefix, moved elsewhere afterwards (relocatable):
# what is there, the CLI and `pltrack plot` from it, examples/embed built
# with find_package(pltrack) against it (its rows are the CLI's), a program
# built with pkg-config, the Python module imported from another folder.
#   test_install_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cmake --install "$build" --prefix "$t/first" >/dev/null
mv "$t/first" "$t/p"
p="$t/p"
for f in bin/pltrack lib/libpltrack.so lib/cmake/pltrack/pltrackConfig.cmake lib/cmake/pltrack/pltrackConfigVersion.cmake \
         lib/pkgconfig/pltrack.pc include/pltrack/pltrack.hpp share/pltrack/plot.py; do
  [ -e "$p/$f" ] || fail "$f not installed"
done
soname=$(readelf -d "$p/lib/libpltrack.so" | sed -n 's/.*SONAME.*\[\(.*\)\]/\1/p')
[ -n "$soname" ] && [ -e "$p/lib/$soname" ] || fail "libpltrack has no SONAME or no file of that name ($soname)"
headers=$(cd "$p/include" && find . -type f | sort)
[ "$headers" = "./pltrack/pltrack.hpp" ] || fail "headers other than the public one: $headers"
if grep -rIl "$t/first" "$p" >/dev/null 2>&1; then fail "an installed file names the prefix it was installed to: $(grep -rIl "$t/first" "$p")"; fi

# The CLI from the tree, and `pltrack plot` (its script beside bin/).
"$p/bin/pltrack" simulate powerline-flight --duration 1 --quiet --out "$t/f.bin"
"$p/bin/pltrack" track "$t/f.bin" --quiet --tracks "$t/cli.csv"
[ "$(wc -l < "$t/cli.csv")" -gt 10 ] || fail "no tracks"
( cd "$t" && "$p/bin/pltrack" plot "$t/cli.csv" --out "$t/plot.png" ) || fail "pltrack plot from the installed tree"
[ -s "$t/plot.png" ] || fail "pltrack plot wrote nothing"

# HDF5 through the tree's own helper process (where libhdf5 was built in).
if [ -e "$build/libexec/pltrack/pltrack-hdf5-reader" ]; then
  "$p/bin/pltrack" convert "$t/f.bin" "$t/f.h5" 2>/dev/null
  "$p/bin/pltrack" convert "$t/f.h5" "$t/back.bin" 2>/dev/null
  cmp "$t/f.bin" "$t/back.bin" || fail "f.bin -> f.h5 -> back.bin differs"
  "$src/tests/install/check_hdf5_helper.sh" "$p/libexec/pltrack/pltrack-hdf5-reader" "$t/f.h5" "$p/bin/pltrack" info
fi

# examples/embed against the moved tree.
cmake -S "$src/examples/embed" -B "$t/embed" -DCMAKE_PREFIX_PATH="$p" >/dev/null
cmake --build "$t/embed" >/dev/null
"$t/embed/pltrack_embed" "$t/f.bin" > "$t/embed.csv" 2>/dev/null
cmp "$t/embed.csv" "$t/cli.csv" || fail "the embed example's rows differ from the CLI's"

# pkg-config.
flags=$(PKG_CONFIG_PATH="$p/lib/pkgconfig" pkg-config --cflags --libs pltrack)
cat > "$t/v.cpp" <<'CPP'
#include <pltrack/pltrack.hpp>
#include <cstdio>
int main() { std::printf("%s\n", pltrack::api::version().c_str()); }
CPP
# shellcheck disable=SC2086
g++ -std=c++17 "$t/v.cpp" -o "$t/v" $flags
v=$(LD_LIBRARY_PATH="$p/lib" "$t/v")
[ -n "$v" ] && grep -q "Version: $v" "$p/lib/pkgconfig/pltrack.pc" || fail "pkg-config program: version '$v'"

# The Python module from the tree, imported from another folder.
if [ -d "$p/lib/python3/dist-packages" ]; then
  ( cd "$t" && PYTHONPATH="$p/lib/python3/dist-packages" /usr/bin/python3 -c "import pltrack; r = pltrack.track('$t/f.bin'); assert len(r.tracks) > 10, r" ) \
    || fail "import pltrack from the installed tree"
fi
echo "install tree: ok ($(cd "$p" && find . -type f | wc -l) files)"

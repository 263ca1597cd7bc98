#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The install test: `cmake --install` into a temporary prefix, then (1) `import mpg` from the
# installed module with Debian's python, (2) mpgc and its man pages, (3) a consumer project built
# with find_package(mpg) that compiles and parses a grammar (ln(0.3^2 * 0.7) is printed) and
# draws a figure through mpg::report, which opens cairo then, and
# (4) the .deb that `cpack -G DEB` builds, with its declared dependencies.
# Usage: run.sh BUILD_DIR SOURCE_DIR FLAVOUR (release: all; sanitize: (1), (3) and (4) are
# skipped: the libraries need the sanitizer runtime and the module is not built).
set -euo pipefail
build=$1 src=$2 flavour=$3
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/usr" > /dev/null
version=$(sed -n 's/^project(mpg VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")

test "$("$prefix/usr/bin/mpgc" --version)" = "mpgc $version"
test -f "$prefix/usr/share/man/man1/mpgc.1"
test -f "$prefix/usr/share/man/man1/mpgc-run.1"
test -f "$prefix/usr/lib/cmake/mpg/mpgConfigVersion.cmake"
test -f "$prefix/usr/include/mpg/frontend/frontend.hpp"
test -f "$prefix/usr/share/doc/mpg/LICENSE"
if [ "$flavour" = sanitize ]; then
  echo "install: consumer, Python module and .deb skipped under the sanitizers"
  exit 0
fi

got=$(cd / && PYTHONPATH="$prefix/usr/lib/python3/dist-packages" /usr/bin/python3 -c \
  "import mpg; print(mpg.__version__, mpg.__file__)")
case "$got" in
  "$version $prefix/usr/lib/python3/dist-packages/mpg/__init__.py") ;;
  *) echo "import mpg gave: $got" >&2; exit 1 ;;
esac

cmake -S "$src/tests/install/consumer" -B "$prefix/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$prefix/usr" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$prefix/consumer" > /dev/null
expected=$(/usr/bin/python3 -c "import math; print(f'{2 * math.log(0.3) + math.log(0.7):.12f}')")
# Then the first line of an SVG figure: mpg::report links no cairo and opens it at the figure.
expected=$(printf '%s\n%s' "$expected" '<?xml version="1.0" encoding="UTF-8"?>')
test "$("$prefix/consumer/consumer")" = "$expected"
readelf -d "$prefix/consumer/consumer" | grep -q 'NEEDED.*libcairo' && { echo "consumer links cairo" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$prefix/deb" > /dev/null)
deb="$prefix/deb/mpg_${version}_amd64.deb"
depends=$(dpkg-deb --field "$deb" Depends)
contents=$(dpkg-deb --contents "$deb")
# The Python pin is the interpreter's own minor version, not a hard-coded one.
pin=$(/usr/bin/python3 -c 'import sys; v = sys.version_info; print(f"python3 (>= {v[0]}.{v[1]}), python3 (<< {v[0]}.{v[1] + 1})")')
for want in libfmt9 libtbb12 python3-numpy libeigen3-dev "$pin"; do
  case "$depends" in *"$want"*) ;; *) echo "$deb does not depend on $want" >&2; exit 1 ;; esac
done
for want in ./usr/bin/mpgc ./usr/lib/python3/dist-packages/mpg/__init__.py \
            ./usr/lib/cmake/mpg/mpgConfig.cmake ./usr/share/man/man1/mpgc-run.1; do
  grep -q " $want\$" <<< "$contents" || { echo "$deb lacks $want" >&2; exit 1; }
done
echo "install: ok (mpgc $version, import mpg, find_package consumer, $(basename "$deb"))"

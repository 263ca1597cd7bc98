#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The install test. (1) `cmake --install` into a temporary prefix: mpgc, its man pages, the CMake
# package and the public headers, which are at most 30, include no PEGTL, TBB or CLI11, and come
# without the test fixtures. (2) The three Debian packages that cpack builds (mpgc, libmpg-dev,
# python3-mpg): their control fields, contents and stripped binaries; each installed in turn with
# dpkg into a scratch root whose package database is the host's (so each package's declared
# dependencies must be installed, nothing is forced), then run: mpgc on an example (the same
# output as the build's mpgc), a consumer project built with find_package(mpg) that compiles
# every installed header on its own and parses a grammar (ln(0.3^2 * 0.7) is printed) and draws
# a figure (cairo, opened at the figure), and `import mpg`. (3) lintian on the packages: no error
# or warning, and each remaining tag overridden with its reason (cmake/deb/*.lintian-overrides).
# Usage: run.sh BUILD_DIR SOURCE_DIR FLAVOUR (sanitize: (1) only; the libraries need the
# sanitizer runtime and the module is not built).
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) flavour=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "install: $*" >&2; exit 1; }
has() { grep -q -- "$2" <<< "$1" || fail "$3"; }

prefix=$work/prefix
cmake --install "$build" --prefix "$prefix/usr" > /dev/null
version=$(sed -n 's/^project(mpg VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
test "$("$prefix/usr/bin/mpgc" --version)" = "mpgc $version" || fail "mpgc --version"
for page in mpgc mpgc-run mpgc-promp-learn; do
  gzip -t "$prefix/usr/share/man/man1/$page.1.gz" || fail "no $page.1.gz"
done
test -f "$prefix/usr/lib/cmake/mpg/mpgConfigVersion.cmake" || fail "no CMake package"
test -f "$prefix/usr/share/doc/mpg/LICENSE" || fail "no LICENSE"
headers=$(cd "$prefix/usr/include/mpg" && find . -name '*.hpp' | sort)
count=$(wc -l <<< "$headers")
[ "$count" -le 30 ] || fail "$count public headers (at most 30)"
has "$headers" './frontend/frontend.hpp' "frontend.hpp not installed"
bad=$(cd "$prefix/usr/include/mpg" && grep -lE '#include *[<"](tao/|tbb/|oneapi/|CLI/)' $headers) &&
  fail "public headers include PEGTL, TBB or CLI11: $bad"
fixtures=$(find "$prefix" -name '*task_suite*' -o -name '*suite_run*' -o -name '*promp_sim*')
[ -z "$fixtures" ] || fail "test fixtures installed: $fixtures"
if [ "$flavour" = sanitize ]; then
  echo "install: ok ($count public headers); packages skipped under the sanitizers"
  exit 0
fi

# (2) The packages.
(cd "$build" && cpack -B "$work/deb" > /dev/null)
revision=$(sed -n '1s/^mpg ([0-9.]*-\([0-9]*\)).*/\1/p' "$src/cmake/deb/changelog")
deb() { echo "$work/deb/$1_${version}-${revision}_amd64.deb"; }
pin=$(/usr/bin/python3 -c 'import sys; v = sys.version_info; print(f"python3 (>= {v[0]}.{v[1]}), python3 (<< {v[0]}.{v[1] + 1})")')
for p in mpgc libmpg-dev python3-mpg; do
  [ -f "$(deb $p)" ] || fail "no $(basename "$(deb $p)") among: $(ls "$work/deb")"
  maintainer=$(dpkg-deb --field "$(deb $p)" Maintainer)
  case "$maintainer" in *@localhost*|"") fail "$p: maintainer '$maintainer'" ;; esac
  [ "$(dpkg-deb --field "$(deb $p)" Description | wc -l)" -ge 3 ] || fail "$p: no long description"
  contents=$(dpkg-deb --contents "$(deb $p)")
  for f in copyright changelog.Debian.gz changelog.gz; do
    has "$contents" " ./usr/share/doc/$p/$f\$" "$p lacks /usr/share/doc/$p/$f"
  done
done
depends=$(dpkg-deb --field "$(deb mpgc)" Depends)
grep -q -- '-dev' <<< "$depends" && fail "mpgc depends on -dev packages: $depends"
for want in libfmt9 libtbb12 libcairo2 libgvc6 libc6; do
  has "$depends" "$want" "mpgc does not depend on $want: $depends"
done
depends=$(dpkg-deb --field "$(deb libmpg-dev)" Depends)
for want in libeigen3-dev libfmt-dev libtbb-dev; do
  has "$depends" "$want" "libmpg-dev does not depend on $want: $depends"
done
for unwanted in tao-pegtl-dev nlohmann-json3-dev libcli11-dev; do
  grep -q -- "$unwanted" <<< "$depends" && fail "libmpg-dev depends on $unwanted"
done
depends=$(dpkg-deb --field "$(deb python3-mpg)" Depends)
for want in "$pin" python3-numpy libfmt9; do
  has "$depends" "$want" "python3-mpg does not depend on $want: $depends"
done
contents=$(dpkg-deb --contents "$(deb mpgc)")
has "$contents" ' ./usr/bin/mpgc$' "mpgc lacks /usr/bin/mpgc"
has "$contents" ' ./usr/share/man/man1/mpgc-run.1.gz$' "mpgc lacks mpgc-run.1.gz"
grep -qE ' ./usr/(include|lib)/' <<< "$contents" && fail "mpgc holds headers or libraries"
contents=$(dpkg-deb --contents "$(deb libmpg-dev)")
has "$contents" ' ./usr/include/mpg/runtime/runtime.hpp$' "libmpg-dev lacks runtime.hpp"
has "$contents" ' ./usr/lib/cmake/mpg/mpgConfig.cmake$' "libmpg-dev lacks mpgConfig.cmake"
has "$contents" ' ./usr/lib/libmpg_ir.a$' "libmpg-dev lacks libmpg_ir.a"
contents=$(dpkg-deb --contents "$(deb python3-mpg)")
has "$contents" ' ./usr/lib/python3/dist-packages/mpg/__init__.py$' "python3-mpg lacks __init__.py"

# Each package into a scratch root, with the host's package database for its dependencies.
root=$work/root
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates"
cp /var/lib/dpkg/status "$root/var/lib/dpkg/status"
touch "$root/var/lib/dpkg/available"
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(--force-not-root)
install_deb() {
  dpkg --root="$root" "${as_root[@]}" --force-script-chrootless --no-triggers -i "$(deb "$1")" \
    > "$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log" >&2; fail "dpkg -i $1"; }
}
install_deb mpgc
readelf -S "$root/usr/bin/mpgc" | grep -q '\.symtab' && fail "mpgc is not stripped"
example=(run "$src/examples/tictactoe/tictactoe.mpg" --start home --target stone=pick_near
         --target field=place_right)
test "$("$root/usr/bin/mpgc" "${example[@]}")" = "$("$build/tools/mpgc" "${example[@]}")" ||
  fail "the installed mpgc runs the example differently"
gzip -dc "$root/usr/share/man/man1/mpgc.1.gz" | grep -q '^\.TH MPGC' || fail "mpgc.1.gz"

install_deb libmpg-dev
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$root/usr" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/consumer" > "$work/consumer.log" 2>&1 || { cat "$work/consumer.log" >&2; fail "consumer"; }
test "$(cat "$work/consumer/header_count.txt")" = "$count" || fail "the consumer compiled other headers"
expected=$(/usr/bin/python3 -c "import math; print(f'{2 * math.log(0.3) + math.log(0.7):.12f}')")
# Then the first line of an SVG figure: mpg::report links no cairo and opens it at the figure.
expected=$(printf '%s\n%s' "$expected" '<?xml version="1.0" encoding="UTF-8"?>')
test "$("$work/consumer/consumer")" = "$expected" || fail "consumer output"
readelf -d "$work/consumer/consumer" | grep -q 'NEEDED.*libcairo' && fail "consumer links cairo"

install_deb python3-mpg
module=$(echo "$root"/usr/lib/python3/dist-packages/mpg/_mpg.*.so)
readelf -S "$module" | grep -q '\.symtab' && fail "the module is not stripped"
grammar=$src/examples/tictactoe/tictactoe.mpg
got=$(cd / && PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 -c \
  "import sys, mpg; print(mpg.__version__, mpg.__file__); sys.stdout.write(mpg.compile(sys.argv[1]).format())" \
  "$grammar")
want=$(printf '%s\n%s' "$version $root/usr/lib/python3/dist-packages/mpg/__init__.py" \
  "$("$root/usr/bin/mpgc" fmt "$grammar")")
test "$got" = "$want" || fail "import mpg gave: $got"

# (3) lintian: errors and warnings fail; info tags are printed for the log.
if ! command -v lintian > /dev/null; then
  fail "lintian is not installed (scripts/install-deps.sh installs it)"
fi
lintian --fail-on error,warning --display-info "$(deb mpgc)" "$(deb libmpg-dev)" \
  "$(deb python3-mpg)" > "$work/lintian.log" 2>&1 || { cat "$work/lintian.log" >&2; fail "lintian"; }
[ -s "$work/lintian.log" ] && { echo "lintian (info):"; cat "$work/lintian.log"; }
echo "install: ok (mpgc $version, $count public headers, $(cd "$work/deb" && echo *.deb), lintian clean)"

#!/usr/bin/env bash
# The installed package works outside the build tree (docs/install.md):
#   install_test.sh BUILD_DIR SOURCE_DIR CMAKE PYTHON WITH_PYTHON_MODULE(1|0)
# installs BUILD_DIR into a fresh prefix inside it, checks the layout (no internal/ headers),
# builds examples/consumer against the prefix with find_package and again with pkg-config, runs
# both from a folder outside the trees and compares their BPFO with the installed freqs CLI, and
# imports the installed Python module.
set -euo pipefail
build=$1 src=$2 cmake=$3 python=$4 with_module=$5
work=$build/install-test
prefix=$work/prefix
rm -rf "$work" && mkdir -p "$work/run"
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log"
for lib in common ingest signal twin fit calibrate update; do
  [ -f "$prefix/lib/libbearingtwin_$lib.a" ] || fail "missing lib/libbearingtwin_$lib.a"
  [ -d "$prefix/include/bearingtwin/$lib" ] || fail "missing include/bearingtwin/$lib"
done
for tool in calibrate features freqs generate simulate update; do
  [ -x "$prefix/bin/$tool" ] || fail "missing bin/$tool"
done
internal=$(find "$prefix/include" -path '*internal*' | head -3)
[ -z "$internal" ] || fail "internal headers installed: $internal"
[ -f "$prefix/lib/cmake/bearingtwin/bearingtwinConfig.cmake" ] || fail "no CMake package config"
# Every installed header compiles on its own against the installed tree (nothing it includes
# was left behind).
for h in $(cd "$prefix/include/bearingtwin" && find . -name '*.h' | sort); do
  echo "#include \"${h#./}\""
done > "$work/all_headers.cc"
c++ -std=c++20 -fsyntax-only -I"$prefix/include/bearingtwin" -I/usr/include/eigen3 "$work/all_headers.cc" \
  || fail "installed headers do not compile"

# Outside every tree: no source checkout, no build folder, no catalog file on the path.
cd "$work/run"
unset BEARINGTWIN_CATALOG
expected=$("$prefix/bin/freqs" --bearing 6205 --rpm 1797 --json |
           "$python" -c 'import json, sys; print("%.6f" % json.load(sys.stdin)["bpfo_hz"])')
check_output() {  # name, output line "bpfo_hz <kinematic> <measured>"
  read -r key kinematic measured <<< "$2"
  [ "$key" = bpfo_hz ] || fail "$1 printed '$2'"
  [ "$kinematic" = "$expected" ] || fail "$1: BPFO $kinematic Hz, freqs says $expected Hz"
  "$python" -c "import sys; k, m = map(float, sys.argv[1:]); sys.exit(abs(m - k) > 0.02 * k)" \
      "$kinematic" "$measured" || fail "$1: measured BPFO line $measured Hz, not within 2% of $kinematic Hz"
  echo "install_test: $1: $2"
}

"$cmake" -S "$src/examples/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$work/consumer-configure.log" || { cat "$work/consumer-configure.log"; fail "configure"; }
"$cmake" --build "$work/consumer" > "$work/consumer-build.log" || { cat "$work/consumer-build.log"; fail "build"; }
check_output "find_package consumer" "$("$work/consumer/consumer")"

export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
c++ -O2 "$src/examples/consumer/main.cc" -o "$work/consumer-pc" $(pkg-config --cflags --static --libs bearingtwin) \
  || fail "pkg-config build"
check_output "pkg-config consumer" "$("$work/consumer-pc")"

if [ "$with_module" != 1 ]; then
  echo "install_test: ok ($prefix; no Python module in this build)"
  exit 0
fi
py_dir=$(find "$prefix/lib" -type d -name bearingtwin -path '*-packages/*' | head -1)
[ -n "$py_dir" ] || fail "no Python module under $prefix/lib"
got=$(PYTHONPATH=$(dirname "$py_dir") "$python" -c 'import bearingtwin as b; print(b.__file__, b.fault_frequencies("6205", 1797)["bpfo"])')
case "$got" in "$py_dir"/__init__.py\ *) ;; *) fail "imported '$got', not the installed module" ;; esac
echo "install_test: ok ($prefix)"

#!/usr/bin/env bash
# cmake --install into a scratch prefix; the installed CLI draws a picture
# (its PLplot module found relative to it); then build a consumer with
# find_package(mhf) (mhf::mhf) and another with pkg-config; both run.
set -eu
build=$1 src=$2 scratch=$3
rm -rf "$scratch"; mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
test -x "$scratch/prefix/bin/mhf"
test -f "$scratch/prefix/include/mhf/mhf.h"
# the installed CLI finds its plotting module relative to itself (the
# prefix here is not the configured one)
"$scratch/prefix/bin/mhf" run "$src/cases/frame6/demo.yaml" -o "$scratch/run" --plot >/dev/null
[ "$(head -c 4 "$scratch/run/history_y6.png" | od -An -tx1 | tr -d ' \n')" = "89504e47" ]
mkdir -p "$scratch/consumer"
cp "$src/examples/linear_peaks.c" "$scratch/consumer/"
cat >"$scratch/consumer/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.16)
project(consumer C)
find_package(mhf REQUIRED)
add_executable(linear_peaks linear_peaks.c)
target_link_libraries(linear_peaks PRIVATE mhf::mhf)
CM
cmake -S "$scratch/consumer" -B "$scratch/consumer/build" -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/consumer/build" >/dev/null
"$scratch/consumer/build/linear_peaks" "$src/cases/frame6/demo.yaml" | grep -q "y6 peak"
pcdir=$(ls -d "$scratch"/prefix/lib*/pkgconfig | head -n1)
libdir=$(dirname "$pcdir")
# the shared library: its SONAME, and it exports the API only
test -f "$libdir/libmhf.a"
soname=$(objdump -p "$libdir/libmhf.so" | awk '$1 == "SONAME" {print $2}')
[ "$soname" = "libmhf.so.0" ] || { echo "FAIL: SONAME is '$soname'"; exit 1; }
if nm -D --defined-only "$libdir/libmhf.so" | awk '{print $NF}' | grep -q '^mhf__'; then
  echo "FAIL: libmhf.so exports internal symbols:"; nm -D --defined-only "$libdir/libmhf.so" | grep mhf__ | head
  exit 1
fi
# pkg-config: linked against libmhf.so (run path to the scratch prefix) ...
PKG_CONFIG_PATH="$pcdir" cc "$src/examples/linear_peaks.c" $(PKG_CONFIG_PATH="$pcdir" pkg-config --cflags mhf) \
  $(PKG_CONFIG_PATH="$pcdir" pkg-config --libs mhf) -Wl,-rpath,"$libdir" -o "$scratch/lp_pc"
"$scratch/lp_pc" "$src/cases/frame6/demo.yaml" | grep -q "y6 peak"
ldd "$scratch/lp_pc" | grep -q "libmhf.so.0 => $libdir" || { echo "FAIL: lp_pc does not use the installed libmhf.so"; exit 1; }
# ... and against libmhf.a with --static's private libraries
PKG_CONFIG_PATH="$pcdir" cc "$src/examples/linear_peaks.c" $(PKG_CONFIG_PATH="$pcdir" pkg-config --cflags mhf) \
  $(PKG_CONFIG_PATH="$pcdir" pkg-config --libs --static mhf | sed 's#-lmhf#'"$libdir"'/libmhf.a#') -o "$scratch/lp_pc_static"
"$scratch/lp_pc_static" "$src/cases/frame6/demo.yaml" | grep -q "y6 peak"
# the Python package (when built): imported from the prefix's site-packages
pydir=$(ls -d "$scratch"/prefix/lib/python3*/site-packages/mhf 2>/dev/null | head -n1)
pymsg=""
if [ -n "$pydir" ]; then
  PYTHONPATH=$(dirname "$pydir") "${MHF_PYTHON_EXE:-/usr/bin/python3}" -c "
import sys, mhf
assert mhf.__file__.startswith(sys.argv[2]), mhf.__file__
r = mhf.read_case(sys.argv[1]).linear()
assert r.y.shape[1] == 6 and r.peaks['displacement'][5] > 0
# mhf.design & co. run the installed mhf (PREFIX/bin/mhf, relative to the package)
import os
exe = os.path.realpath(mhf.executable())
assert exe == os.path.realpath(sys.argv[3]), (exe, sys.argv[3])
d = mhf.design(sys.argv[1], 'y6=8')
assert d['feasible'] and d['target'] == {'key': 'y6', 'value': 8}, d
" "$src/cases/frame6/demo.yaml" "$pydir" "$scratch/prefix/bin/mhf"
  pymsg="; the Python package imports from $(basename "$(dirname "$(dirname "$pydir")")")/site-packages, runs, and runs the installed mhf"
fi
echo "PASS: the installed CLI draws; find_package(mhf), pkg-config (shared and static) consumers build and run; libmhf.so.0 exports no mhf__ symbol$pymsg"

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
libdir=$(ls -d "$scratch"/prefix/lib*/pkgconfig | head -n1)
PKG_CONFIG_PATH="$libdir" cc "$src/examples/linear_peaks.c" $(PKG_CONFIG_PATH="$libdir" pkg-config --cflags mhf) \
  $(PKG_CONFIG_PATH="$libdir" pkg-config --libs --static mhf) -o "$scratch/lp_pc"
"$scratch/lp_pc" "$src/cases/frame6/demo.yaml" | grep -q "y6 peak"
echo "PASS: the installed CLI draws; find_package(mhf) and pkg-config consumers build and run"

#!/usr/bin/env bash
# Installs penmime into a temporary prefix, builds runtime/examples against it
# with find_package(penmime), and runs both examples (C++ and C) on a package
# and a pen trace: they must agree and the figure must walk forward. The C
# example is built twice more, as C users do: from a C-only CMake project, and
# with the compiler and pkg-config alone; both must print what the first did.
#   installed_examples.sh BUILD_DIR SOURCE_DIR PACKAGE TRACE [LINKER_FLAGS]
# LINKER_FLAGS: what a sanitizer build's library needs at link time.
set -euo pipefail
build=$1 source=$2 package=$3 trace=$4 linker_flags=${5:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/runtime/examples" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_EXE_LINKER_FLAGS="$linker_flags" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/replay_cpp" "$package" "$trace" >"$work/cpp.txt"
"$work/build/replay_c" "$package" "$trace" >"$work/c.txt"
cat "$work/cpp.txt"
# Same path from both APIs (the C example parses the trace with sscanf: last-digit differences).
paste -d' ' "$work/cpp.txt" "$work/c.txt" | awk '
  NF != 10 || $2 != $7 { print "C and C++ differ: " $0; bad = 1 }
  function off(a, b) { return a - b > 0.005 || b - a > 0.005 }
  off($3, $8) || off($4, $9) || off($5, $10) { print "C and C++ differ: " $0; bad = 1 }
  END { exit bad }'
[ "$(wc -l <"$work/cpp.txt")" = "$(wc -l <"$work/c.txt")" ]
# The last line's z (world +Z, metres) must show the figure walked forward over a metre.
awk 'END { if ($5 < 1.0) { print "the figure did not walk forward: z = " $5; exit 1 } }' "$work/cpp.txt"

mkdir "$work/c-only"
cat >"$work/c-only/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.20)
project(c_only C)
find_package(penmime REQUIRED)
add_executable(replay_c_only "$source/runtime/examples/replay.c")
target_link_libraries(replay_c_only PRIVATE penmime::runtime)
CMAKE
cmake -S "$work/c-only" -B "$work/c-only/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_EXE_LINKER_FLAGS="$linker_flags" >/dev/null
cmake --build "$work/c-only/build" >/dev/null
"$work/c-only/build/replay_c_only" "$package" "$trace" | cmp - "$work/c.txt"

# shellcheck disable=SC2046  # pkg-config prints separate words
cc "$source/runtime/examples/replay.c" -o "$work/replay_pkg_config" $linker_flags \
  $(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs penmime)
"$work/replay_pkg_config" "$package" "$trace" | cmp - "$work/c.txt"

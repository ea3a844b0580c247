#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then compiles and runs a plain C99 program
# against it through pkg-config (the C API as a C user sees it).
set -euo pipefail
build_dir=$1
src_dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build_dir" --prefix "$tmp/prefix" --component dev > /dev/null
export PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig"
cc -std=c99 -Wall -Wextra -Werror -pedantic "$src_dir/upgrade.c" -o "$tmp/upgrade" \
  $(pkg-config --cflags --libs stratview) -lm
LD_LIBRARY_PATH="$tmp/prefix/lib" "$tmp/upgrade"

#!/usr/bin/env bash
# A folder that runs qtrace on another x86-64 Linux machine that has a Vulkan driver but none of the
# build's packages (a GPU server, say), to measure it there:
#
#   tools/bundle.sh [DIR]        default DIR: out/bundle
#
# It builds qtrace without image files (cmake -DQTRACE_IMAGE_IO=OFF, Release, into build-bundle/):
# OpenImageIO and the libraries it pulls in (about 300 MiB on Debian 12) are left out, so the
# bundle renders, benchmarks and writes statistics, CSV and JSON, and refuses PNG and EXR outputs
# with a message. DIR then holds
#   qtrace          a launcher: runs lib/qtrace with lib/ first on the library path
#   lib/            the binary and every shared library it loads beyond the C library (glibc), the
#                   Vulkan loader included; the machine's own Vulkan driver (its ICD) is used
#   scenes/, tools/ the scenes of this repository, tools/paper-bench.sh (the measurement of
#                   docs/results.md), tools/bench-table.py and tools/plot-report.py
# The target needs glibc 2.36 or newer (Debian 12's) and a Vulkan driver; VK_DRIVER_FILES points
# the loader at a driver's JSON file where it is not in a standard place. DIR is written under a
# temporary name and renamed when complete.
set -euo pipefail
cd "$(dirname "$0")/.."
dest=${1:-out/bundle}

tools/install-deps.sh
cmake -S . -B build-bundle -G Ninja -DCMAKE_BUILD_TYPE=Release -DQTRACE_IMAGE_IO=OFF -DQTRACE_BUILD_TESTS=OFF >/dev/null
cmake --build build-bundle -j"$(nproc)" --target qtrace

tmp="$dest.tmp-$$"
trap 'rm -rf "$tmp"' EXIT
rm -rf "$tmp"
mkdir -p "$tmp/lib" "$tmp/tools"
cp build-bundle/tools/qtrace "$tmp/lib/qtrace"
# Every library the dynamic linker resolves for it, except glibc's own, which must match the
# target's dynamic linker.
glibc() { case "$1" in libc.so.* | libm.so.* | libdl.so.* | libpthread.so.* | librt.so.* | libresolv.so.* | ld-linux*) ;; *) return 1 ;; esac; }
resolved() { ldd "$1" | awk '/=> \// { print $1, $3 }'; }
resolved build-bundle/tools/qtrace | while read -r name path; do
  glibc "$name" || cp -L "$path" "$tmp/lib/$name"
done
# With lib/ on the library path, as the launcher sets it, each of them comes from the bundle.
LD_LIBRARY_PATH="$tmp/lib" resolved "$tmp/lib/qtrace" | while read -r name path; do
  glibc "$name" || [ "$(dirname "$path")" = "$tmp/lib" ] ||
    { echo "bundle.sh: $name resolves to $path, outside the bundle" >&2; exit 1; }
done
cat >"$tmp/qtrace" <<'EOF'
#!/bin/sh
# qtrace from tools/bundle.sh: the binary in lib/, with the libraries beside it.
here=$(dirname "$(readlink -f "$0")")
LD_LIBRARY_PATH="$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" exec "$here/lib/qtrace" "$@"
EOF
chmod +x "$tmp/qtrace"
cp -r scenes "$tmp/scenes"
cp tools/paper-bench.sh tools/bench-table.py tools/plot-report.py "$tmp/tools/"

rm -rf "$dest"
mv "$tmp" "$dest"
trap - EXIT
echo "wrote $dest ($(du -sh "$dest" | cut -f1)): run $dest/qtrace devices"

#!/usr/bin/env bash
# Installs the Debian 12 packages qtrace needs (with --fuzz, also clang for tools/fuzz.sh). Idempotent: packages already present are skipped,
# and apt is not touched at all when everything is installed. Uses sudo when not root.
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev libvulkan1 mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-dev glslang-tools spirv-tools
  libopenimageio-dev openimageio-tools libglm-dev libglfw3-dev
  libgtest-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  xvfb xauth openscad
  python3-matplotlib
)

# tools/fuzz.sh only: clang and its runtime libraries (libFuzzer, the sanitizers).
if [ "${1:-}" = "--fuzz" ]; then
  PKGS+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "qtrace: installing ${#missing[@]} Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

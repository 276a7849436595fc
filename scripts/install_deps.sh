#!/usr/bin/env bash
# Installs tileshade's build and test dependencies from Debian's package archive (idempotent).
set -euo pipefail
packages=(clang-19 lld-19 llvm-19 llvm-19-dev liblld-19-dev libclang-cpp19-dev libclang-19-dev libclang-rt-19-dev libglm-dev libopenexr-dev
          catch2 nlohmann-json3-dev zlib1g-dev libpng-dev ninja-build cmake distcc libsodium-dev libcpp-httplib-dev chromium
          libtinyobjloader-dev libtinygltf-dev libembree-dev libstb-dev unzip valgrind)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs what mars needs on a fresh Debian machine (as root, or with sudo), builds it in
# ./build, installs it under $PREFIX (default /usr/local: mars in bin/, its man page, a bash
# completion, the Mars example in share/mars/) and runs the main job on the bundled Mars
# rover example with the installed mars (scripts/demo.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${PREFIX:-/usr/local}

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
# python3-paho-mqtt: the reference executor of `mars run` over MQTT (examples/executor/).
packages=(g++ cmake make libcli11-dev libfmt-dev nlohmann-json3-dev catch2 python3 graphviz
  libmosquitto-dev mosquitto python3-paho-mqtt)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi

# The tests are built by scripts/test.sh (same flags, so it reuses this build); a user who
# only wants mars does not wait for them.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMARS_WERROR=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build build -j"$(nproc)"
mkdir -p "$prefix" 2>/dev/null || $sudo mkdir -p "$prefix"
if [ -w "$prefix" ]; then
  cmake --install build --prefix "$prefix" >/dev/null
else
  $sudo cmake --install build --prefix "$prefix" >/dev/null
fi
echo "(installed $prefix/bin/mars, man mars, bash completion, examples in $prefix/share/mars)"
case ":$PATH:" in
  *":$prefix/bin:"*) ;;
  *) echo "note: $prefix/bin is not on your PATH; add it: export PATH=\"$prefix/bin:\$PATH\"" ;;
esac
MARS="$prefix/bin/mars" bash scripts/demo.sh

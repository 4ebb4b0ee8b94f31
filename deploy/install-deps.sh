#!/usr/bin/env bash
# Installs every build, test and runtime dependency of frogger from Debian's packages.
# Non-interactive and idempotent: safe to run on every build.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libnlopt-cxx-dev libnlopt-dev libfcl-dev libccd-dev libassimp-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libqhull-dev libglpk-dev liborocos-kdl-dev libkdl-parser-dev
  libcli11-dev nlohmann-json3-dev libssl-dev liburdfdom-tools
  libcpp-httplib-dev libminizip-dev
  clang-14 libclang-rt-14-dev
  libmujoco-dev libosmesa6-dev libegl-dev libpng-dev xvfb python3-matplotlib
  python3 python3-numpy python3-grpcio python3-protobuf
  python3-pip python3-setuptools python3-wheel python3-venv python3-tqdm python3-scipy
  docker-compose
)

# The Node.js interoperability test needs node and npm; a machine may already carry a Node.js
# from elsewhere (which bundles npm and conflicts with Debian's npm package): keep it then.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"

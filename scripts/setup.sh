#!/usr/bin/env bash
# Installs what vitrum needs to build and test on Debian 12: Debian packages through apt-get
# (as root), and the Khronos glTF validator from npm into tools/node_modules. Does nothing when
# everything is already there. Without root it prints the exact command to run and fails.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
    g++ cmake make pkg-config
    libtinygltf-dev nlohmann-json3-dev libstb-dev libglm-dev libcli11-dev
    libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libglfw3-dev
    libgtest-dev libbenchmark-dev libembree-dev gnuplot-nox python3
    libimgui-dev xvfb valgrind
    clang-14 libclang-rt-14-dev assimp-testmodels
)
# Node.js runs the glTF validator in the tests; any installed node and npm will do.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for package in "${packages[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
    [[ "$status" == "install ok installed" ]] || missing+=("$package")
done

if ((${#missing[@]})); then
    if [[ $(id -u) -eq 0 ]]; then
        echo "setup: installing ${missing[*]}"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    else
        echo "setup: missing Debian packages: ${missing[*]}" >&2
        echo "setup: run: sudo apt-get install ${missing[*]}" >&2
        exit 1
    fi
fi

if [[ ! -f tools/node_modules/gltf-validator/package.json ]]; then
    echo "setup: installing the Khronos glTF validator (npm) into tools/node_modules"
    (cd tools && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi

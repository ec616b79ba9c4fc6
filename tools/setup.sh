#!/usr/bin/env bash
# Installs exactly the Debian 12 packages multiarm needs. Safe to run twice:
# `apt-get update` runs only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake git
  libompl-dev ompl-demos
  libfcl-dev libccd-dev
  libhwy-dev  # Highway: the collision module's SIMD narrow phase
  libeigen3-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-program-options-dev
  liburdfdom-dev libtinyxml-dev libtinyxml2-dev
  libyaml-cpp-dev
  nlohmann-json3-dev
  googletest libgtest-dev libgmock-dev
  libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-yaml
  chromium
  zlib1g-dev
  clang-14 libclang-rt-14-dev  # tools/fuzz.sh: libFuzzer with ASan/UBSan
  libasan8 libubsan1           # tools/sanitizers.sh (gcc's runtimes; build-essential brings them too)
  libcli11-dev
  clang-format-14
  pybind11-dev python3-pytest  # the Python module (python/) and its tests (tests/python/)
  slurm-wlm munge              # tests/slurm: a single-node Slurm runs the bench job array
  parallel                     # tests/cli: the GNU parallel recipe of docs/benchmarks.md
)

# Node.js and npm build and test the browser viewer; install Debian's only when there is no `node`.
if ! command -v node >/dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present" >&2
fi

# The viewer's npm packages (three, urdf-loader, esbuild, playwright-core), pinned by
# tools/viewer/package-lock.json, into tools/viewer/node_modules; only when one is missing.
viewer_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/viewer"
for m in three urdf-loader esbuild playwright-core; do
  if [[ ! -f "$viewer_dir/node_modules/$m/package.json" ]]; then
    echo "setup: npm ci in tools/viewer" >&2
    (cd "$viewer_dir" && npm ci --no-audit --no-fund)
    break
  fi
done

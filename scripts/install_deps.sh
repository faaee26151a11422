#!/usr/bin/env bash
# Installs the Debian bookworm packages synil needs, only those missing (checked with dpkg).
set -euo pipefail

PACKAGES=(
  build-essential cmake git catkin ros-base-dev
  libroscpp-dev python3-rospy librosbag-dev python3-rosbag python3-rostest librostest-dev
  python3-roslaunch rosbash ros-message-generation ros-message-runtime
  libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev
  libdiagnostic-msgs-dev libdiagnostic-updater-dev ros-robot-state-publisher rviz
  python3-std-msgs python3-sensor-msgs python3-geometry-msgs python3-diagnostic-msgs
  libboost-dev libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libhdf5-dev libtorch-dev libgloo-dev libmujoco-dev
  libqhull-dev libopenblas0-pthread libblas-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  python3-numpy python3-scipy python3-sklearn python3-matplotlib python3-h5py python3-torch
  clang-14 libfuzzer-14-dev
  libtf2-dev libtf2-msgs-dev python3-tf2-msgs
  pybind11-dev python3-pytest python3-psutil clang-format
  libchipmunk-dev
  dpkg-dev lintian
)

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "synil: installing missing Debian packages: ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
    SUDO=sudo
  else
    echo "error: these Debian packages are missing and installing them needs root:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"

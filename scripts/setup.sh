#!/usr/bin/env bash
# Set-up on a fresh Debian machine: installs what is missing, configures, builds, then
#   scripts/setup.sh run [runner options]   runs the default scene (2D dam break) into out/
#   scripts/setup.sh test [ctest options]   runs the whole test suite (unit + validation)
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-}
case "$mode" in
  run | test) shift ;;
  *) echo "usage: scripts/setup.sh run|test [options]" >&2; exit 2 ;;
esac

# The library and the runner; the test suite also builds the Python module (pybind11, NumPy,
# pytest), reads the output with VTK's reader (python3-vtk9 with NumPy), plots with matplotlib,
# runs the viewer under Xvfb, fuzzes the scene-file parser with clang, runs the distributed
# parts under OpenMPI's mpirun (their pressure solve can use hypre's BoomerAMG) and builds the
# mesh-distance comparison against OpenVDB (its CMake module needs Boost.Iostreams).
packages=(cmake g++ make libtbb-dev libeigen3-dev libxsimd-dev libtomlplusplus-dev libcli11-dev
  libassimp-dev catch2 libbenchmark-dev)
configure_flags=()
if [ "$mode" = test ]; then
  packages+=(python3 python3-dev pybind11-dev python3-pytest python3-vtk9 python3-numpy
    python3-matplotlib python3-pil libglfw3-dev libimgui-dev libstb-dev xvfb xauth libgl1-mesa-dri
    clang libopenmpi-dev openmpi-bin libhypre-dev libopenvdb-dev libboost-iostreams-dev)
  configure_flags+=(-DMPS_BUILD_VIEWER=ON -DMPS_BUILD_PYTHON=ON -DMPS_WITH_MPI=ON
    -DMPS_WITH_OPENVDB=ON)
fi
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Every Python module that the tests and scripts import, with the Debian package that brings it,
# checked with the interpreter the tests run (/usr/bin/python3: a python3 earlier on PATH may be
# another one without Debian's modules). --no-install-recommends pulls no module a test needs
# unless it is listed here.
if [ "$mode" = test ]; then
  python_modules=(numpy:python3-numpy matplotlib:python3-matplotlib vtk:python3-vtk9
    pytest:python3-pytest PIL:python3-pil)
  for entry in "${python_modules[@]}"; do
    module=${entry%%:*}
    if ! /usr/bin/python3 -c "import $module" 2>/dev/null; then
      echo "setup: /usr/bin/python3 cannot import $module: install the Debian package ${entry#*:}" >&2
      exit 1
    fi
  done
fi

# The distributed tests start their ranks with OpenMPI's launcher.
if [ "$mode" = test ] && ! command -v mpirun >/dev/null; then
  echo "setup: mpirun not found: install the Debian package openmpi-bin" >&2
  exit 1
fi

build=${MPS_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${configure_flags[@]}"
cmake --build "$build" -j"$(nproc)"

if [ "$mode" = run ]; then
  exec "$build/samples/mps_run" --output out/dam_break_2d "$@"
else
  cd "$build"
  # Two tests at a time: most are simulations whose two threads overlap poorly (docs/performance.md).
  exec ctest --output-on-failure -j"$(nproc)" "$@"
fi

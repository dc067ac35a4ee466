#!/usr/bin/env bash
# Build and test the Gatun ParaView 5.11 plugin on a fresh Debian 12 machine (as root):
#   1. apt-get install what the plugin tree needs (paraview-dev, xvfb, ...), skipped when present.
#      NOT python3-paraview: it conflicts with python3-vtk9, which the main build needs.
#   2. unpack python3-paraview (same version as the installed paraview) into <build>/python3-paraview:
#      its wrap hierarchy files are needed to build the plugin, its Python modules by pvbatch
#   3. configure (-DGATUN_PARAVIEW_PLUGIN=ON) and build the plugin and its test program with -j2
#   4. ctest -L plugin: the server-manager proxy test, the pvbatch volume-rendering test and the
#      paraview GUI smoke test (under xvfb-run); when the vtkGatun module has
#      vtkGatunStreamingRayCaster, also the "Gatun Volume" representation in pvbatch and the GUI,
#      the pvbatch example, and pvserver (1 process and mpiexec -n 2) with a Python client
#
#   bash Plugin/ci.sh [build directory, default build-plugin (relative to the repository)]
#
# Environment: GATUN_JOBS (default 2).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-build-plugin}
case $build in /*) ;; *) build=$repo/$build ;; esac
jobs=${GATUN_JOBS:-2}
t_start=$(date +%s)
step() { echo; echo "==== Plugin/ci.sh: $* ($(( $(date +%s) - t_start )) s)"; }

# ---- 1. packages -------------------------------------------------------------------------------
# openmpi-bin: mpiexec for the two-rank client/server test (ParaView is built with Open MPI).
packages=(cmake make g++ pkg-config libzstd-dev liblzma-dev libglm-dev paraview-dev xvfb xauth openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  step "installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "Plugin/ci.sh: missing packages ${missing[*]}; run as root or install them first" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
if dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "install ok installed"; then
  echo "Plugin/ci.sh: note: python3-paraview is installed (it conflicts with python3-vtk9, which the main build needs)"
fi

# ---- 2. python3-paraview, unpacked, not installed -----------------------------------------------
pvroot=$build/python3-paraview
mkdir -p "$build"
if [ ! -f "$pvroot/usr/lib/python3/dist-packages/paraview/simple.py" ]; then
  step "unpacking python3-paraview into $pvroot"
  version=$(dpkg-query -W -f='${Version}' paraview)
  downloads=$build/downloads
  rm -rf "$downloads" "$pvroot"
  mkdir -p "$downloads"
  # apt-get download writes to the current directory; _apt may not be able to, which only
  # costs a warning ("Download is performed unsandboxed as root").
  (cd "$downloads" && apt-get download "python3-paraview=$version")
  dpkg-deb -x "$downloads"/python3-paraview_*.deb "$pvroot"
  rm -rf "$downloads"
fi

# ---- 3. configure and build ----------------------------------------------------------------------
step "configuring $build"
cmake -S "$repo" -B "$build" \
  -DCMAKE_BUILD_TYPE=Release \
  -DGATUN_PARAVIEW_PLUGIN=ON \
  -DGATUN_BUILD_TESTING=ON \
  -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DGATUN_PARAVIEW_PYTHON_ROOT="$pvroot"
# Only what the plugin tests need: the plugin (with the core and the module) and the proxy test.
# The core's own unit tests, also configured in this tree, belong to the main build.
step "building GatunPlugin and TestGatunPluginProxies (-j$jobs)"
cmake --build "$build" -j "$jobs" --target GatunPlugin TestGatunPluginProxies

# ---- 4. tests -------------------------------------------------------------------------------------
step "testing"
# A failed test runs once more (and its first failure stays in the log): the two-rank MPI tests
# failed about once in fifteen runs in session 4 (a blank Gatun Volume screenshot through a
# 2-rank pvserver, a hang of the ranks in ParaView's ordered compositing). One cause, an Xvfb
# that reset between clients, is fixed (-noreset); the hang is not understood (Plugin/README.md,
# "The two-rank MPI tests were flaky").
ctest --test-dir "$build" -L plugin --output-on-failure --timeout 600 --repeat until-pass:2
step "done: plugin at $build/lib/paraview-5.11/plugins/GatunPlugin/GatunPlugin.so"

#!/usr/bin/env bash
# Builds the interface package ros/bearing_monitor_msgs (the messages in msg/) with cmake
# against the ROS 2 Jazzy wheels of the venv made by setup-python-env.sh, and installs it
# into that venv, so that `from bearing_monitor_msgs.msg import FaultSeverity` works there
# with no further environment variables. Cached: skipped when msg/ and the package files
# are unchanged since the last successful build.
#
# Usage: launch-scripts/build-interfaces.sh      (after setup-python-env.sh; calls it)
#   BEARING_ROS_VENV=DIR   venv folder (default .cache/ros-venv)
# On a machine with a normal ROS 2 Jazzy install use colcon instead:
#   source /opt/ros/jazzy/setup.bash && colcon build --packages-select bearing_monitor_msgs
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"

VENV="$(launch-scripts/setup-python-env.sh | tail -n 1)"
PKG="$ROOT/ros/bearing_monitor_msgs"
BUILD="$ROOT/.cache/ros-interfaces-build"
STAMP="$VENV/.bearing-interfaces-built"

inputs_hash() {
    cat "$ROOT"/msg/*.msg "$PKG/package.xml" "$PKG/CMakeLists.txt" \
        "$ROOT/ros/cmake/fix_wheel_include_dirs.cmake" | sha256sum | cut -d' ' -f1
}
WANT="$(inputs_hash)"
if [[ -f "$STAMP" ]] && [[ "$(cat "$STAMP")" == "$WANT" ]]; then
    echo "build-interfaces: bearing_monitor_msgs is up to date in $VENV" >&2
    exit 0
fi

start=$(date +%s)
rm -f "$STAMP"
mkdir -p "$(dirname "$BUILD")"   # .cache/ may not exist when the venv lives elsewhere
export PATH="$VENV/bin:$PATH"
export AMENT_PREFIX_PATH="$VENV"
export CMAKE_PREFIX_PATH="$VENV"
cmake -S "$PKG" -B "$BUILD" \
    -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$VENV" \
    -DPython3_EXECUTABLE="$VENV/bin/python" \
    -DBUILD_TESTING=OFF \
    -DCMAKE_PROJECT_INCLUDE="$ROOT/ros/cmake/fix_wheel_include_dirs.cmake" \
    > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log" >&2; exit 1; }
cmake --build "$BUILD" --parallel "${BEARING_BUILD_JOBS:-2}" > "$BUILD.build.log" 2>&1 \
    || { tail -n 60 "$BUILD.build.log" >&2; exit 1; }
cmake --install "$BUILD" > "$BUILD.install.log" 2>&1 \
    || { tail -n 30 "$BUILD.install.log" >&2; exit 1; }
"$VENV/bin/python" -c "from bearing_monitor_msgs.msg import VibrationBatch, ShaftSpeed, FaultSeverity, DiagnosticSpectrum, TachometerPulses, ConditionTrend; assert FaultSeverity.ERROR == 2 and DiagnosticSpectrum.MODEL == 2 and ConditionTrend.DANGER == 2"
printf '%s' "$WANT" > "$STAMP"
echo "build-interfaces: bearing_monitor_msgs built and installed into $VENV in $(( $(date +%s) - start )) s" >&2

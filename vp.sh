#!/usr/bin/env bash
# Set-up, build and run on Debian 12 (as root, or with sudo available).
#   ./vp.sh reproduce   install what is missing, build (Release), run the paper reproduction
#   ./vp.sh test        install what is missing, build, run the whole test suite (ctest)
#   ./vp.sh build       install what is missing and build only
#   ./vp.sh sanitize    build with ASan + UBSan in build-asan and run the test suite there
#   ./vp.sh fuzz [S]    install clang, build the config parser fuzzer in build-fuzz, run it S
#                       seconds (default 300); findings are written to build-fuzz/findings/
set -euo pipefail
cd "$(dirname "$0")"

PKGS="build-essential cmake pkg-config ccache libsystemc-dev libopencv-core-dev libopencv-imgproc-dev \
libopencv-imgcodecs-dev libpng-dev libeigen3-dev libboost-program-options-dev libgtest-dev nlohmann-json3-dev python3-matplotlib \
gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib libunicorn-dev libcapstone-dev"
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

install_missing() {
  local missing=()
  for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "vp.sh: installing ${missing[*]}" >&2
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
  fi
}

build() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-}" in
  reproduce)
    install_missing
    build
    shift
    "$BUILD_DIR"/scenarios/reproduce "$@"
    ;;
  test)
    install_missing
    build
    (cd "$BUILD_DIR" && ctest --output-on-failure -j "$JOBS")
    ;;
  build)
    install_missing
    build
    ;;
  sanitize)
    install_missing
    cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZVP_SANITIZE=ON >/dev/null
    cmake --build build-asan -j "$JOBS"
    (cd build-asan && ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --output-on-failure -j "$JOBS")
    ;;
  fuzz)
    PKGS="$PKGS clang" install_missing
    CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
    cmake --build build-fuzz -j "$JOBS" --target fuzz_config
    mkdir -p build-fuzz/corpus build-fuzz/findings
    cp scenarios/configs/*.ini build-fuzz/corpus/ 2>/dev/null || true
    ASAN_OPTIONS=detect_leaks=0 build-fuzz/tests/fuzz_config -max_total_time="${2:-300}" \
      -max_len=4096 -artifact_prefix=build-fuzz/findings/ build-fuzz/corpus
    ;;
  *)
    echo "usage: ./vp.sh reproduce|test|build|sanitize|fuzz [seconds]" >&2
    exit 2
    ;;
esac

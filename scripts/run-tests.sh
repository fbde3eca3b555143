#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs what it needs (Python packages from PyPI; the
# doctest framework and a headless Chromium from Debian's packages when missing), then runs the
# C++ tests (ctest, plain and under AddressSanitizer + UndefinedBehaviorSanitizer) and the Python
# tests (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
venv=${BOGIE_VENV:-.venv}

# Debian's packages: doctest for the C++ tests, a headless Chromium to render the HTML report.
missing=()
[ -f /usr/include/doctest/doctest.h ] || missing+=(doctest-dev)
command -v chromium-headless-shell >/dev/null || missing+=(chromium-headless-shell)
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing ${missing[*]} (Debian)"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi

echo "== Python environment $venv and the package with its test extras"
[ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet cmake ninja
"$venv/bin/python" -m pip install --quiet ".[test]"

export PATH="$PWD/$venv/bin:$PATH"
jobs=$(nproc 2>/dev/null || echo 2)

run_ctest() {  # $1: build folder, then extra CMake options
  local dir=$1
  shift
  cmake -S . -B "$dir" -G Ninja -DBOGIE_BUILD_TESTS=ON -DPython_EXECUTABLE="$PWD/$venv/bin/python" "$@" >/dev/null
  cmake --build "$dir" --parallel "$jobs"
  ctest --test-dir "$dir" --output-on-failure
}

echo "== C++ tests (Release)"
run_ctest build/ctest -DCMAKE_BUILD_TYPE=Release
echo "== C++ tests under AddressSanitizer and UndefinedBehaviorSanitizer"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  run_ctest build/ctest-sanitize -DCMAKE_BUILD_TYPE=Debug -DBOGIE_SANITIZE=ON

echo "== Python tests"
"$venv/bin/python" -m pytest -q

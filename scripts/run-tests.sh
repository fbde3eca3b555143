#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs what it needs (Python packages from PyPI; the
# doctest framework and a headless Chromium from Debian's packages when missing), then runs the
# C++ tests (ctest, under AddressSanitizer + UndefinedBehaviorSanitizer) and the Python tests
# (pytest). The C++ tests run once, in a Debug build with the sanitizers: the optimised build is
# the one pip made, which every Python test exercises; an optimised build of the tests as well
# would cost 4 minutes of the suite's 15 (7.5 with the sanitizers) and find what these find.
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

echo "== C++ tests under AddressSanitizer and UndefinedBehaviorSanitizer"
build=build/ctest-sanitize
cmake -S . -B "$build" -G Ninja -DBOGIE_BUILD_TESTS=ON -DPython_EXECUTABLE="$PWD/$venv/bin/python" \
  -DCMAKE_BUILD_TYPE=Debug -DBOGIE_SANITIZE=ON >/dev/null
cmake --build "$build" --parallel "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir "$build" --output-on-failure \
  --parallel "$jobs"

echo "== Python tests"
"$venv/bin/python" -m pytest -q

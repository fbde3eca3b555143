#!/usr/bin/env bash
# The HTML API reference of the installed bogie package, generated from its docstrings by pdoc
# (https://pdoc.dev; pip install '.[docs]').
#
#   scripts/build-api-docs.sh [OUTPUT_DIR]      (default: api-docs; then open OUTPUT_DIR/index.html)
#
# PYTHON names the interpreter whose bogie is documented (default python3), for example
#   PYTHON=.venv/bin/python bash scripts/build-api-docs.sh
set -euo pipefail

out=${1:-api-docs}
python=${PYTHON:-python3}

if ! "$python" -c "import pdoc" 2>/dev/null; then
  echo "pdoc is not installed for $python: pip install '.[docs]' (or pip install pdoc)" >&2
  exit 1
fi

# bogie's packages have an __all__ that names functions and classes, and pdoc documents only the
# submodules named there: list every public module (no part with a leading underscore) explicitly.
read -r -a modules < <("$python" -c '
import pkgutil
import bogie
names = sorted(m.name for m in pkgutil.walk_packages(bogie.__path__, "bogie.")
               if not any(part.startswith("_") for part in m.name.split(".")))
print(" ".join(["bogie"] + names))
')
version=$("$python" -c 'import bogie; print(bogie.__version__)')

"$python" -m pdoc --docformat numpy --footer-text "bogie $version" \
  --output-directory "$out" "${modules[@]}"
echo "API reference of bogie $version (${#modules[@]} modules): $out/index.html"

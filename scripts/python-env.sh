#!/usr/bin/env bash
# Creates .venv with the pinned packages of requirements.txt, then installs the project's own
# package (python/, import name uav_track, console script uav-track) in editable mode, so its
# code is used from the checkout as it is. Once per version of requirements.txt and
# python/pyproject.toml.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/.venv"
stamp="$venv/.requirements.sha256"
want=$(cat "$root/requirements.txt" "$root/python/pyproject.toml" | sha256sum | cut -d' ' -f1)
if [ -x "$venv/bin/python" ] && [ "$(cat "$stamp" 2>/dev/null)" = "$want" ]; then
  exit 0
fi
python=${PYTHON:-python3}
echo "setting up $venv with $($python --version)"
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet -r "$root/requirements.txt"
# The build backend (setuptools) is one of the pins: no isolated build environment to download.
"$venv/bin/python" -m pip install --quiet --no-deps --no-build-isolation -e "$root/python"
echo "$want" > "$stamp"

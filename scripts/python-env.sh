#!/usr/bin/env bash
# Creates .venv with the pinned packages of requirements.txt, once per version of that file.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/.venv"
stamp="$venv/.requirements.sha256"
want=$(sha256sum "$root/requirements.txt" | cut -d' ' -f1)
if [ -x "$venv/bin/python" ] && [ "$(cat "$stamp" 2>/dev/null)" = "$want" ]; then
  exit 0
fi
python=${PYTHON:-python3}
echo "setting up $venv with $($python --version)"
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet -r "$root/requirements.txt"
echo "$want" > "$stamp"

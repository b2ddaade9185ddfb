#!/usr/bin/env bash
# Every test of the project: formatting and lints, Rust unit and integration tests, then the
# packaged FMUs through fmpy and libcosimpy (pytest). Installs what it needs.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/python-env.sh
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo test"
cargo test --workspace --release
echo "== fmu-build"
cargo run --release --quiet -p fmu-build
echo "== pytest (packaged FMUs through fmpy and libcosimpy)"
.venv/bin/python -m pytest tests/python -q "$@"
echo "== valgrind memcheck (C master closed loop, FMU states, fuzzer)"
SKIP_BUILD=1 bash scripts/valgrind.sh

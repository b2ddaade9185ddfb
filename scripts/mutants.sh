#!/usr/bin/env bash
# Mutation testing of the law, the plant and the FMI layer with cargo-mutants (pinned; installed
# into target/tools on first use). Time-boxed for a shared 2-core machine: scoped by file, one
# job, a per-mutant timeout, and the fast test set that catches real bugs (the library's unit
# tests and tests/closed_loop.rs, release profile). Survivors and their reasons: docs/mutants.md.
#
#   scripts/mutants.sh                   # the default files below
#   scripts/mutants.sh src/plant/*.rs    # other files (globs as cargo-mutants --file takes them)
#   MUTANTS_LIST=1 scripts/mutants.sh    # only list the mutants
#
# Output: mutants.out/ (caught.txt, missed.txt, timeout.txt, unviable.txt, outcomes.json).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
version=27.1.0
tools="$root/target/tools"
if ! "$tools/bin/cargo-mutants" mutants --version 2>/dev/null | grep -qF "$version"; then
  echo "installing cargo-mutants $version into $tools"
  cargo install --locked --root "$tools" "cargo-mutants@$version"
fi
export PATH="$tools/bin:$PATH"
if [ $# -eq 0 ]; then
  set -- src/control/law.rs src/control/design_model.rs src/control/reference.rs \
    src/control/envelope.rs src/plant/dynamics.rs src/plant/mod.rs src/fmi2/state.rs
fi
files=()
for f in "$@"; do files+=(--file "$f"); done
if [ -n "${MUTANTS_LIST:-}" ]; then
  exec cargo mutants --list "${files[@]}"
fi
exec cargo mutants "${files[@]}" --jobs 1 --timeout "${MUTANTS_TIMEOUT:-90}" \
  --build-timeout "${MUTANTS_BUILD_TIMEOUT:-600}" --profile release \
  --output "$root" -- --lib --test closed_loop

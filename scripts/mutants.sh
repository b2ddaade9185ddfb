#!/usr/bin/env bash
# Mutation testing of the law, the plant and the FMI layer with cargo-mutants (pinned; installed
# into target/tools on first use). Time-boxed for a shared 2-core machine: scoped by file, one
# job, a per-mutant timeout, and the fast test set that catches real bugs (the library's unit
# tests, release profile: they catch all five bugs of docs/closed-loop-bounds.md; add
# tests/closed_loop.rs with MUTANTS_TESTS="--lib --test closed_loop"). Survivors and their
# reasons: docs/mutants.md.
#
#   scripts/mutants.sh                   # the default files below (~1000 mutants: hours)
#   scripts/mutants.sh src/fmi2/state.rs # other files (globs as cargo-mutants --file takes them)
#   MUTANTS_LIST=1 scripts/mutants.sh    # only list the mutants
#   MUTANTS_ARGS='--re "in derivative"' scripts/mutants.sh src/plant/dynamics.rs
#                                        # only the mutants whose name matches
#   MUTANTS_ARGS=--in-place ...          # mutate this tree itself (a scratch copy: no rebuild
#                                        # of the dependencies in a temporary copy)
#   MUTANTS_PROFILE=release ...          # the profile the mutants are built with (default
#                                        # `mutants`: release code generation, incremental, no
#                                        # debug info; Cargo.toml says why)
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
eval "extra=(${MUTANTS_ARGS:-})"
if [ -n "${MUTANTS_LIST:-}" ]; then
  exec cargo mutants --list "${files[@]}" "${extra[@]}"
fi
# The test selection goes to every cargo invocation (--cargo-arg), the build included: otherwise
# cargo-mutants builds each mutant with `cargo test --no-run` for every target (all integration
# tests and examples relinked per mutant, 3-10x the build time of the selected tests alone).
read -r -a tests <<< "${MUTANTS_TESTS:---lib}"
selection=()
for t in "${tests[@]}"; do selection+=("--cargo-arg=$t"); done
exec cargo mutants "${files[@]}" "${extra[@]}" "${selection[@]}" --no-shuffle \
  --timeout "${MUTANTS_TIMEOUT:-120}" --build-timeout "${MUTANTS_BUILD_TIMEOUT:-600}" \
  --profile "${MUTANTS_PROFILE:-mutants}" --output "$root"

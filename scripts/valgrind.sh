#!/usr/bin/env bash
# Memory safety of the packaged FMUs under valgrind memcheck (about 30 s):
#  1. a plain C master (tests/python/hostile/valgrind_driver.c, compiled here with gcc) that
#     dlopens both FMUs, flies the paper's closed loop for 60 s at 5 Hz, exercises FMU states
#     with good, truncated, flipped and foreign blobs, makes refused calls, frees everything and
#     dlcloses: any valgrind error or definite leak fails (--error-exitcode=1); then the same
#     loop, states and blobs through the FMI 3.0 files;
#  2. the random call-sequence fuzzers (tests/python/hostile/fuzz_fmi.py on the FMI 2.0 files,
#     fuzz_fmi3.py on the FMI 3.0 files, every FMU) under PYTHONMALLOC=malloc; only errors and
#     definite leaks with a frame in one of the FMU libraries count (valgrind_filter.py), since
#     CPython itself is not valgrind-clean.
# Options (environment): FUZZ_SEQUENCES (default 300), LOOP_SECONDS (closed loop, default 60),
# SKIP_BUILD=1 (use the FMUs already in target/fmu).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
hostile=tests/python/hostile
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
if [ "${SKIP_BUILD:-0}" != 1 ]; then
  cargo run --release --quiet -p fmu-build
fi
bash scripts/python-env.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for id in UavPlant TrackingController UavPlant6Dof TrajectoryGenerator; do
  mkdir -p "$work/$id" "$work/fmi3/$id"
  "$root/.venv/bin/python" -m zipfile -e "$root/target/fmu/$id.fmu" "$work/$id"
  "$root/.venv/bin/python" -m zipfile -e "$root/target/fmu/fmi3/$id.fmu" "$work/fmi3/$id"
done
gcc -std=c11 -D_GNU_SOURCE -O1 -g -Wall -Wextra -Werror -o "$work/driver" "$hostile/valgrind_driver.c" -ldl -lm

vg=(valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite
    --keep-debuginfo=yes --num-callers=40)

echo "== valgrind: C master, closed loop ${LOOP_SECONDS:-60} s + FMU states + refused calls"
start=$(date +%s)
status=0
"${vg[@]}" --error-exitcode=1 --log-file="$work/driver.log" \
  "$work/driver" "$work/UavPlant" "$work/TrackingController" "${LOOP_SECONDS:-60}" || status=1
grep -E "ERROR SUMMARY|definitely lost|in use at exit|All heap blocks" "$work/driver.log" | sed 's/^==[0-9]*== /  /'
echo "  ($(( $(date +%s) - start )) s)"

echo "== valgrind: C master, the same through the FMI 3.0 files"
start=$(date +%s)
"${vg[@]}" --error-exitcode=1 --log-file="$work/driver3.log" \
  "$work/driver" "$work/fmi3/UavPlant" "$work/fmi3/TrackingController" "${LOOP_SECONDS:-60}" fmi3 || status=1
grep -E "ERROR SUMMARY|definitely lost|in use at exit|All heap blocks" "$work/driver3.log" | sed 's/^==[0-9]*== /  /'
echo "  ($(( $(date +%s) - start )) s)"

for fuzzer in fuzz_fmi.py fuzz_fmi3.py; do
  echo "== valgrind: $fuzzer, ${FUZZ_SEQUENCES:-300} sequences (PYTHONMALLOC=malloc, FMU frames only)"
  start=$(date +%s)
  PYTHONMALLOC=malloc HOSTILE_FMU_DIR="$work" "${vg[@]}" --xml=yes --xml-file="$work/$fuzzer.xml" \
    .venv/bin/python "$hostile/$fuzzer" --seed 1 --sequences "${FUZZ_SEQUENCES:-300}"
  .venv/bin/python "$hostile/valgrind_filter.py" "$work/$fuzzer.xml" || status=1
  echo "  ($(( $(date +%s) - start )) s)"
done
[ $status = 0 ] && echo "valgrind: clean" || { echo "valgrind: FAILED (logs above)"; grep -A30 "Invalid\|uninitialised\|definitely lost in" "$work/driver.log" "$work/driver3.log" | head -80 || true; }
exit $status

#!/usr/bin/env bash
# Instructions per fmi2DoStep of each FMU, counted by callgrind: repeatable to a few parts per
# million whatever else runs on the machine, so a speed regression shows as a number even where
# wall-clock benchmarks (benches/fmi_step.rs) are disturbed by load. The same cases as
# fmi_step: the paper's closed loop (3 m/s wind from the east, 100 s transient not counted) at
# 0.2 s and 0.02 s and with a 1.6 s command link; the 6-DOF plant on a course ramp of 1/16 rad/s
# after 20 s. Only the C ABI is driven (benches/instructions.c), so any commit can be measured:
#
#   bash benches/instructions.sh            # this tree (builds the FMU libraries first)
#   bash benches/instructions.sh OTHER_TREE # another checkout, built there (its own target/)
#
# Needs valgrind and a C compiler. Prints one line per case: instructions per fmi2DoStep.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tree="$(cd "${1:-$here}" && pwd)"
steps="${STEPS:-200}"
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind is not installed" >&2; exit 1; }

target="${CARGO_TARGET_DIR:-$tree/target}"
(cd "$tree" && CARGO_TARGET_DIR="$target" cargo build --release --quiet \
    -p uav-plant-fmu -p uav-plant-6dof-fmu -p tracking-controller-fmu)
lib="$target/release"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cc -O1 -o "$work/instructions" "$here/benches/instructions.c" -ldl

guid() { grep -o 'guid="[^"]*"' "$tree/modelDescription/$1.xml" | head -1 | sed 's/guid="\(.*\)"/\1/'; }
vr() { # the value reference of variable $2 in model description $1
    grep -o "name=\"$2\" valueReference=\"[0-9]*\"" "$tree/modelDescription/$1.xml" | sed 's/.*valueReference="\([0-9]*\)"/\1/'
}

count() { # MEASURED PLANT H LATENCY TRANSIENT_STEPS
    local out="$work/callgrind.out"
    valgrind --tool=callgrind --toggle-collect=measured_do_step --callgrind-out-file="$out" \
        "$work/instructions" "$1" "$lib/lib$(plant_lib "$2").so" "$(guid "$2")" \
        "$lib/libtracking_controller.so" "$(guid TrackingController)" "$3" "$4" "$5" "$steps" \
        "$(vr "$2" environment.windEast)" "$(vr "$2" link.latency)" \
        "$(vr TrackingController link.latency)" 2>"$work/valgrind.log" \
        || { cat "$work/valgrind.log" >&2; exit 1; }
    local total
    total="$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$out")"
    echo $((total / steps))
}
plant_lib() { case "$1" in UavPlant) echo uav_plant ;; UavPlant6Dof) echo uav_plant_6dof ;; esac; }

echo "instructions per fmi2DoStep ($steps steps counted), $(cd "$tree" && git rev-parse --short HEAD 2>/dev/null || echo "$tree")"
printf '%-50s %12s\n' "UavPlant fmi2DoStep/0.2" "$(count plant UavPlant 0.2 0 500)"
printf '%-50s %12s\n' "UavPlant fmi2DoStep/0.02" "$(count plant UavPlant 0.02 0 5000)"
printf '%-50s %12s\n' "UavPlant fmi2DoStep/0.2 latency 1.6 s" "$(count plant UavPlant 0.2 1.6 500)"
printf '%-50s %12s\n' "UavPlant6Dof fmi2DoStep/0.2" "$(count plant6dof UavPlant6Dof 0.2 0 100)"
printf '%-50s %12s\n' "UavPlant6Dof fmi2DoStep/0.02" "$(count plant6dof UavPlant6Dof 0.02 0 1000)"
printf '%-50s %12s\n' "TrackingController fmi2DoStep/0.2" "$(count controller UavPlant 0.2 0 500)"
printf '%-50s %12s\n' "TrackingController fmi2DoStep/0.02" "$(count controller UavPlant 0.02 0 5000)"
printf '%-50s %12s\n' "TrackingController fmi2DoStep/0.2 latency 1.6 s" "$(count controller UavPlant 0.2 1.6 500)"

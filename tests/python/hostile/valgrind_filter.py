#!/usr/bin/env python3
"""Counts the valgrind (memcheck --xml=yes) errors that concern the FMUs: those with a frame in
one of the FMU libraries (UavPlant.so, TrackingController.so, UavPlant6Dof.so,
TrajectoryGenerator.so, of either FMI version) in any of their stacks (the error's own stack, or where the
block was allocated or freed). The interpreter's own noise (CPython under PYTHONMALLOC=malloc,
ctypes, libffi, dlopen) has no such frame and is only counted in the totals.

Usage: valgrind_filter.py FILE.xml   -> exit 1 when an FMU error or definite FMU leak is found.
"""

import sys
import xml.etree.ElementTree as ET
from collections import Counter

LIBS = ("UavPlant.so", "TrackingController.so", "UavPlant6Dof.so", "TrajectoryGenerator.so")


def main(path):
    root = ET.parse(path).getroot()
    total = Counter()
    ours = []
    for e in root.iter("error"):
        kind = e.findtext("kind")
        total[kind] += 1
        objs = [f.findtext("obj") or "" for f in e.iter("frame")]
        if any(o.endswith(LIBS) for o in objs):
            # Leaks count only when definite, as --errors-for-leak-kinds=definite.
            if kind.startswith("Leak_") and kind != "Leak_DefinitelyLost":
                continue
            what = e.findtext("what") or e.findtext("xwhat/text") or ""
            fn = next((f.findtext("fn") for f in e.iter("frame") if (f.findtext("obj") or "").endswith(LIBS)), "?")
            ours.append(f"{kind}: {what} (in {fn})")
    print(f"valgrind: {sum(total.values())} reports in total {dict(total)}; "
          f"{len(ours)} involve the FMU libraries")
    for o in ours[:50]:
        print("  " + o)
    return 1 if ours else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))

"""A long soak of the paper's closed loop in light turbulence through the packaged FMUs.

UavPlant and TrackingController (both FMI 2.0 or both FMI 3.0, `--fmi 2|3`) are driven through
their C API by the ctypes bindings of the hostile harness (tests/python/hostile/fmi.py, fmi3.py),
Gauss-Seidel at 0.2 s, the paper's wind (3 m/s from the west) plus light Dryden turbulence
(environment.turbulence = true, W20 = 15 kt, seed 1: the LightTurbulence.ssp set). Every simulated
hour it reports:

- the tracking error |eta - eta_d| (`error.tracking`): max and RMS over the hour;
- every exchanged value and the tracking error finite, at every step (a NaN stops the soak);
- the cost of a step: microseconds of fmi2DoStep / fmi3DoStep per FMU (wall clock), the hour's
  mean and its best block of 1000 steps, and the CPU time of this thread per communication step
  (both FMUs and the master's loop); all three follow the load of a shared machine;
- the resident set size of the process (which holds both FMUs), sampled every 1000 steps;
- the serialized FMU-state size of both instances (fmi*SerializedFMU*Size of a state got then).

At the end it compares the first and the last hour (the first hour without its first 300 s, the
start transient) and exits non-zero unless: the RMS error of the last hour is within 25 % of the
first's and the day's least-squares trend of the hourly RMS is under 10 % of its mean; the last
hour's max is under twice the median hourly max (a gust extreme is one sample: the RMS is the
stationarity test, the max only must not run away); the RSS grew by at most 2 MB after the first
hour; at the end, the pair that flew the whole run costs at most 25 % more per step than a fresh
pair flown beside it in alternating 1000-step blocks (best block of ten each, up to three such
comparisons and the lowest ratio kept: the same load for both, so the ratio is what the run
itself did; the hourly figures are reported, not judged); the
state sizes never changed. A day takes 30-60 s per FMI version here: a bench, not CI;
tests/python/test_soak.py runs one hour of it per version in CI.

usage: .venv/bin/python tests/python/hostile/soak.py [--fmi 2|3] [--hours 24] [--json FILE]
(build the FMUs first: cargo run --release -p fmu-build)
"""

from __future__ import annotations

import argparse
import ctypes as C
import json
import math
import os
import sys
import time
from pathlib import Path

import fmi
import fmi3

H = 0.2
STEPS_PER_HOUR = round(3600 / H)
RSS_EVERY = 1000
PLANT_PARAMETERS = {"environment.windEast": 3.0, "environment.turbulenceW20": 7.716}
PLANT_FLAGS = {"environment.turbulence": 1, "environment.turbulenceSeed": 1}  # Boolean, Integer
EXCHANGE_OUT = [f"{g}.{a}" for g in ("position", "velocity", "wind") for a in ("north", "east", "down")]
COMMANDS = [f"command.{a}" for a in ("airspeed", "course", "altitude")]
SETTLE = 300.0  # s of the first hour left out of its error figures (the start transient)


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


class Unit:
    """One instance with pre-built value-reference arrays, so that the loop allocates nothing."""

    def __init__(self, binding, name: str):
        self.v = binding
        self.lib = binding.Library(name)
        self.inst = binding.Instance(self.lib, f"soak-{name}")
        self.md = self.inst.md

    def vrs(self, names):
        return fmi.vr_array([self.md.vr[n] for n in names]), len(names)

    def getter(self, names):
        vr, n = self.vrs(names)
        out = (C.c_double * n)()
        c = self.inst.c
        if self.v is fmi:
            fn = self.lib.GetReal
            return lambda: (fn(c, vr, n, out), out)[1]
        fn = self.lib.GetFloat64
        return lambda: (fn(c, vr, n, out, n), out)[1]

    def setter(self, names):
        vr, n = self.vrs(names)
        c = self.inst.c
        if self.v is fmi:
            fn = self.lib.SetReal
            return lambda values: fn(c, vr, n, values)
        fn = self.lib.SetFloat64
        return lambda values: fn(c, vr, n, values, n)

    def state_size(self) -> int:
        s, st = self.inst.get_state()
        assert s == fmi.OK, self.inst.log
        s, size = self.inst.state_size(st)
        assert s == fmi.OK, self.inst.log
        self.inst.free_state(st)
        return size


class Loop:
    """A plant and a controller of one FMI version, initialized for the scenario, flown
    Gauss-Seidel by `fly`."""

    def __init__(self, binding):
        self.plant, self.ctrl = plant, ctrl = Unit(binding, "UavPlant"), Unit(binding, "TrackingController")
        assert plant.inst.setup() == fmi.OK and ctrl.inst.setup() == fmi.OK
        assert plant.inst.set_reals(PLANT_PARAMETERS) == fmi.OK, plant.inst.log
        for name, x in PLANT_FLAGS.items():
            assert plant.inst.set_value(plant.md.by_name[name], x) == fmi.OK, plant.inst.log
        for u in (plant, ctrl):
            assert u.inst.enter() == fmi.OK and u.inst.exit() == fmi.OK, u.inst.log
        self.get_plant, self.set_ctrl = plant.getter(EXCHANGE_OUT), ctrl.setter(EXCHANGE_OUT)
        self.get_ctrl, self.set_plant = ctrl.getter(COMMANDS + ["error.tracking"]), plant.setter(COMMANDS)
        pc, cc = plant.inst.c, ctrl.inst.c
        if binding is fmi:
            self.step_p = lambda t: plant.lib.DoStep(pc, t, H, 1)
            self.step_c = lambda t: ctrl.lib.DoStep(cc, t, H, 1)
        else:
            flags = [C.c_bool(), C.c_bool(), C.c_bool(), C.c_double()]
            refs = [C.byref(x) for x in flags]
            self.step_p = lambda t: plant.lib.DoStep(pc, t, H, True, *refs)
            self.step_c = lambda t: ctrl.lib.DoStep(cc, t, H, True, *refs)
        self.t = 0.0

    def fly(self, n: int, settle: float = 0.0) -> dict:
        """n communication steps; the error figures leave out t <= settle. Raises SystemExit on
        a refused step or a value that is not finite."""
        get_plant, set_ctrl, get_ctrl, set_plant = self.get_plant, self.set_ctrl, self.get_ctrl, self.set_plant
        step_p, step_c = self.step_p, self.step_c
        commands = (C.c_double * 3)()
        clock = time.perf_counter_ns
        isfinite = math.isfinite
        t = self.t
        err_max = sq = 0.0
        counted = 0
        ns_p = ns_c = 0
        block_p = block_c = 0
        best_p = best_c = math.inf
        rss_max = 0
        cpu0 = time.thread_time_ns()
        for k in range(n):
            values = get_plant()
            set_ctrl(values)
            t0 = clock()
            sc = step_c(t)
            t1 = clock()
            out = get_ctrl()
            commands[0], commands[1], commands[2] = out[0], out[1], out[2]
            set_plant(commands)
            t2 = clock()
            sp = step_p(t)
            t3 = clock()
            if sc != fmi.OK or sp != fmi.OK:
                raise SystemExit(f"t = {t:.1f} s: DoStep controller {sc}, plant {sp}: "
                                 f"{self.ctrl.inst.log} {self.plant.inst.log}")
            block_c += t1 - t0
            block_p += t3 - t2
            e = out[3]
            if not (isfinite(e) and all(isfinite(x) for x in values) and all(isfinite(x) for x in out)):
                raise SystemExit(f"t = {t:.1f} s: a value is not finite: {list(values)} {list(out)}")
            t += H
            if t > settle:
                err_max = max(err_max, e)
                sq += e * e
                counted += 1
            if (k + 1) % RSS_EVERY == 0 or k == n - 1:
                rss_max = max(rss_max, rss_bytes())
                size = RSS_EVERY if (k + 1) % RSS_EVERY == 0 else (k + 1) % RSS_EVERY
                best_p, best_c = min(best_p, block_p / size), min(best_c, block_c / size)
                ns_p, ns_c = ns_p + block_p, ns_c + block_c
                block_p = block_c = 0
        cpu_us = (time.thread_time_ns() - cpu0) / n / 1e3
        self.t = t
        return {
            "sim_time_s": round(t, 3), "error_max_m": err_max, "error_rms_m": math.sqrt(sq / max(counted, 1)),
            "plant_us_per_step": ns_p / n / 1e3, "controller_us_per_step": ns_c / n / 1e3,
            "plant_best_us_per_step": best_p / 1e3, "controller_best_us_per_step": best_c / 1e3,
            "cpu_us_per_step": cpu_us, "rss_mb": rss_max / 2**20,
        }


def aged_against_fresh(aged: Loop, binding, rounds: int = 10) -> dict:
    """The step cost of the loop that has flown the whole run against a fresh pair flown at the
    same time (past its start transient), in alternating blocks of 1000 steps: both see the same
    load of the machine, so their ratio is the slow-down the run itself caused."""
    fresh = Loop(binding)
    fresh.fly(3 * RSS_EVERY)  # 600 s: past the start transient
    best = {"aged": math.inf, "fresh": math.inf}
    for _ in range(rounds):
        for name, loop in (("aged", aged), ("fresh", fresh)):
            r = loop.fly(RSS_EVERY)
            best[name] = min(best[name], r["plant_best_us_per_step"] + r["controller_best_us_per_step"])
    return {"aged_us_per_step": best["aged"], "fresh_us_per_step": best["fresh"],
            "ratio": best["aged"] / best["fresh"]}


def soak(version: int, hours: float, segment_s: float = 3600.0) -> dict:
    """Flies `hours` and reports every `segment_s` (an hour for the day-long soak; the CI test
    takes 10-minute segments of one hour). Raises SystemExit on a refused step or a NaN."""
    binding = fmi if version == 2 else fmi3
    loop = Loop(binding)
    hours_out = []
    wall0 = time.monotonic()
    total_steps = round(hours * STEPS_PER_HOUR)
    per_segment = round(segment_s / H)
    for segment in range(math.ceil(total_steps / per_segment)):
        n = min(per_segment, total_steps - segment * per_segment)
        row = {"segment": segment + 1, **loop.fly(n, settle=SETTLE if segment == 0 else 0.0),
               "plant_state_bytes": loop.plant.state_size(), "controller_state_bytes": loop.ctrl.state_size(),
               "wall_s": time.monotonic() - wall0}
        hours_out.append(row)
        print(json.dumps(row), flush=True)
    # Up to three comparisons, the lowest ratio kept: a slow-down the run caused shows in every
    # one, a burst of load on the machine in one.
    versus = aged_against_fresh(loop, binding)
    for _ in range(2):
        if versus["ratio"] <= 1.1:
            break
        versus = min(versus, aged_against_fresh(loop, binding), key=lambda x: x["ratio"])
    print(json.dumps({"aged_against_fresh": versus}), flush=True)
    first, last = hours_out[0], hours_out[-1]
    rms = [h["error_rms_m"] for h in hours_out]
    maxima = sorted(h["error_max_m"] for h in hours_out)
    median_max = maxima[len(maxima) // 2]
    hours_x = list(range(len(rms)))
    mean_x, mean_rms = sum(hours_x) / len(rms), sum(rms) / len(rms)
    spread = sum((x - mean_x) ** 2 for x in hours_x)
    slope = sum((x - mean_x) * (r - mean_rms) for x, r in zip(hours_x, rms)) / spread if spread else 0.0
    trend = slope * len(rms)  # m of RMS over the whole run
    checks = {
        "RMS error stationary (last hour within 25 % of the first)":
            abs(last["error_rms_m"] - first["error_rms_m"]) <= 0.25 * first["error_rms_m"],
        "RMS error trend over the run under 10 % of its mean": abs(trend) <= 0.1 * mean_rms,
        "last hour's max error under twice the median hourly max": last["error_max_m"] <= 2 * median_max,
        "RSS growth after the first hour <= 2 MB": max(h["rss_mb"] for h in hours_out) - first["rss_mb"] <= 2.0,
        "step cost flat (the aged pair within 25 % of a fresh pair flown beside it)": versus["ratio"] <= 1.25,
        "state sizes constant": len({(h["plant_state_bytes"], h["controller_state_bytes"])
                                     for h in hours_out}) == 1,
    }
    return {"fmi": version, "hours": hours, "steps": total_steps, "wall_s": time.monotonic() - wall0,
            "first": first, "last": last, "rms_trend_m": trend, "median_hourly_max_m": median_max,
            "aged_against_fresh": versus,
            "per_hour": hours_out, "checks": checks}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--fmi", type=int, choices=(2, 3), default=2)
    p.add_argument("--hours", type=float, default=24.0)
    p.add_argument("--segment", type=float, default=3600.0, help="seconds per reported segment")
    p.add_argument("--json", help="write the result here")
    a = p.parse_args(argv)
    result = soak(a.fmi, a.hours, a.segment)
    if a.json:
        Path(a.json).write_text(json.dumps(result, indent=1) + "\n")
    for name, ok in result["checks"].items():
        print(f"{'ok  ' if ok else 'FAIL'} {name}")
    print(f"FMI {a.fmi}: {a.hours:g} h simulated ({result['steps']} steps) in {result['wall_s']:.1f} s")
    return 0 if all(result["checks"].values()) else 1


if __name__ == "__main__":
    sys.exit(main())

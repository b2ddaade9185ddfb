"""The identify command's report and plot: what was flown, what was fitted, what is written
and why. ``result`` is the uav_track.identify.autopilot.Identification (a layer above)."""

from __future__ import annotations

import math

import numpy as np

from uav_track.identify.altitude_loop import GAIN_NAME
from uav_track.identify.experiments import CHANNELS, UNITS, delayed, shown
from uav_track.identify.fits import CourseForm


def report(result, parameters: dict | None = None, notes=()) -> str:
    s = result.settle_times
    lines = [f"settled on the hold commands after {s[0]:.1f} s (over all {len(s)} flights {min(s):.1f}-{max(s):.1f} s)",
             "limits (largest rate held 5 s after a small / a big step; course: the steady turn rate with the error held 90 / 150 deg; 'limit' when it did not grow with the step):"]
    for c, lim in result.limits.items():
        u = UNITS[c] + "/s"
        text = (f"  {c:9} {shown(c, lim.small_peak):8.3f} / {shown(c, lim.big_peak):8.3f} {u:7} for x{lim.step_ratio:.1f}: "
                + (f"limit {shown(c, lim.value):.3f} {u}" if lim.saturated else f"no limit seen (at least {shown(c, lim.value):.3f} {u})"))
        if lim.bank is not None:
            text += f"; bank up to {math.degrees(lim.bank):.1f} deg, roll rate up to {math.degrees(lim.roll_rate):.1f} deg/s"
        lines.append(text)
    lines += ["step responses, first order plus dead time  y' = (K u(t - theta) - y)/T:",
              f"  {'channel':9} {'step':>8} {'gain K':>8} {'T (s)':>8} {'theta (s)':>10} {'answers after (s)':>18} {'residual':>14}"]
    for c in CHANNELS:
        f = result.steps[c]
        lines.append(f"  {c:9} {shown(c, result.step_sizes[c]):8.3g} {f.gain:8.3f} {f.time_constant:8.3f} {f.delay:10.3f} "
                     f"{result.onsets[c]:18.3f} {shown(c, f.residual):10.4f} {UNITS[c]}")
    so = result.second_order
    if so is not None:
        lines.append(f"  course, second order behind a bank limit of {math.degrees(so.bank_limit):.1f} deg (both course steps): "
                     f"T = {so.time_constant:.3f} s, bank lag {so.bank_lag:.3f} s, residual {math.degrees(so.residual):.4f} deg")
    lines.append(f"latency (earliest answer of any channel): {result.latency:.3f} s")
    lines.append("steady lag behind ramps, over the rate, behind the delayed command:")
    for c, tau in result.ramp_time_constants.items():
        rate_unit = "m/s^2" if c == "airspeed" else "m/s"
        lines.append(f"  {c:9} at {result.ramp_rates[c]:.3g} {rate_unit}: " + ("left out" if tau is None else f"T = {tau:.3f} s"))
    lines.append(f"steady turns at {', '.join(f'{w:g}' for w in result.turn_rates)} rad/s, course lag = T x course rate "
                 "(course form) or T x (g/V0) atan(V_a psi'/g) (heading-rate form):")
    for form in result.course_forms.values():
        if not math.isfinite(form.time_constant):
            lines.append(f"  {form.name + ' form':18} not available (the plant has no heading output, nor velocity)")
            continue
        lines.append(f"  {form.name + ' form':18} T = {form.time_constant:.3f} s   residual {form.residual:.3f} deg "
                     f"of {form.lag_rms:.3f} deg lag")
    if result.course_forms:
        if result.calm:
            lines.append("  calm air: the two forms are the same here; give a wind (--plant environment.windEast=3) to tell them apart")
        else:
            lines.append(f"  better: {'heading-rate' if result.heading_rate_form else 'course'} form")
    for c in ("airspeed", "altitude"):
        step_t, ramp_t = result.steps[c].time_constant, result.ramp_time_constants[c]
        if ramp_t is not None and abs(step_t - ramp_t) > 0.3 * max(step_t, 0.1):
            lines.append(f"  note: {c} answers a step with T = {step_t:.2f} s but follows a ramp with {ramp_t:.2f} s "
                         "(not first order; integral action?): the controller leads steady rates, so it gets the ramp's")
    if result.altitude_loop is not None:
        lines.append(f"altitude outer loop ({GAIN_NAME}, (C13)): {result.altitude_loop.why}")
    if result.coupling is not None:
        lines.append(f"airspeed-to-altitude coupling (autopilot.airspeedToAltitude*, (C14)): {result.coupling.why}")
    for d in result.dropped:
        lines.append(f"left out: {d}")
    for n in notes:
        lines.append(f"note: {n}")
    lines.append("controller parameters:")
    for name, value in (parameters if parameters is not None else result.controller_parameters()).items():
        lines.append(f"  {name} = {str(value).lower() if isinstance(value, bool) else value}")
    return "\n".join(lines)


def plot(result, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for ax, c in zip(axes.flat, CHANNELS):
        f = result.flights[c + " step"]
        scale = math.degrees(1.0) if c == "course" else 1.0
        y0 = f.output[c][f.t <= f.t0 + 1e-9][-1]
        s = f.t - f.t0
        ax.plot(s, (f.output[c] - y0) * scale, label="plant")
        fit = result.steps[c]
        ax.plot(s, fit.response(f.t, f.t0, result.step_sizes[c]) * scale, "--",
                label=f"K={fit.gain:.2f}, T={fit.time_constant:.2f} s, theta={fit.delay:.2f} s")
        ax.plot(s, (f.command[c] - y0) * scale, ":", color="gray", label="command")
        ax.set_xlim(-2.0, s[-1])
        ax.set_title(f"{c} step")
        ax.set_xlabel("time after the step (s)")
        ax.set_ylabel(UNITS[c])
        ax.legend(fontsize=8)
    ax = axes.flat[3]
    nan = CourseForm("", math.nan, math.nan, math.nan)
    course, heading = result.course_forms.get("course", nan), result.course_forms.get("heading-rate", nan)
    for key, (s, e, chi_rate, psi_rate) in result.turns.items():
        line, = ax.plot(s, np.degrees(e), label=f"{key} rad/s")
        ax.plot(s, np.degrees(course.time_constant * chi_rate), "--", color=line.get_color(), lw=0.8)
        if psi_rate is not None:
            ax.plot(s, np.degrees(heading.time_constant * psi_rate), ":", color=line.get_color(), lw=1.2)
    if math.isfinite(course.time_constant):
        ax.plot([], [], "k--", lw=0.8, label=f"course form T chi': T={course.time_constant:.2f} s, rms {course.residual:.2f} deg")
    if math.isfinite(heading.time_constant):
        ax.plot([], [], "k:", label=f"heading-rate form T psi': T={heading.time_constant:.2f} s, rms {heading.residual:.2f} deg")
    ax.set_title("course lag in steady turns (behind the delayed command)")
    ax.set_xlabel("time after the turn began (s)")
    ax.set_ylabel("deg")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)

"""One hour of the soak (soak.py beside this file) per FMI version: the paper's loop in light turbulence
through the FMUs' C API, in 10-minute segments. The day-long run is the bench; this keeps its
properties in CI (about 1.5 s of flying per version)."""

from __future__ import annotations

import soak


def test_an_hour_in_turbulence_stays_finite_bounded_and_the_same_size(built_fmus, figures):
    runs = {v: soak.soak(v, hours=1.0, segment_s=600.0) for v in (2, 3)}
    for v, r in runs.items():
        segments = r["per_hour"]
        assert len(segments) == 6 and r["steps"] == 18000
        # No NaN (soak raises on one) and no refused step: the whole hour was flown.
        assert segments[-1]["sim_time_s"] == 3600.0
        checks = r["checks"]
        for name in ("state sizes constant", "RSS growth after the first hour <= 2 MB"):
            assert checks[name], (v, name, segments)
        # The step cost (the pair that flew the hour against a fresh one) is the bench's
        # figure, not asserted here: on a shared 2-core machine it follows the load.
        figures(f"FMI {v}: step cost, aged against fresh pair", r["aged_against_fresh"]["ratio"])
        # Light turbulence: the documented 300 s flights have max 4.9-16.4 m and RMS 2.2-5.3 m.
        assert max(s["error_max_m"] for s in segments) < 30.0, segments
        assert all(s["error_rms_m"] < 8.0 for s in segments), segments
        figures(f"FMI {v}: max error over the hour (m)", max(s["error_max_m"] for s in segments))
        figures(f"FMI {v}: serialized plant state (bytes)", segments[0]["plant_state_bytes"])
        figures(f"FMI {v}: serialized controller state (bytes)", segments[0]["controller_state_bytes"])
    # The two versions are one model: the same errors, bit for bit.
    assert [s["error_rms_m"] for s in runs[2]["per_hour"]] == [s["error_rms_m"] for s in runs[3]["per_hour"]]

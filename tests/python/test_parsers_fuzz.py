"""Property-based tests (Hypothesis) of the Python readers of files a user writes: the parameter
sets of ``uav_track.parameter_sets`` (JSON) and the campaign specs of ``uav_track.campaign.spec``
(TOML). Every input either reads into values that are finite numbers, booleans or strings, or is
refused with the reader's one-line exception (ParameterSetError / SpecError) naming the file;
never another exception, a hang (each input has 60 s) or a non-finite number. Written sets read
back as they were. Fixed budgets, derandomized (the same inputs every run); the number of inputs
tried is printed among the measured figures."""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import re
import signal
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uav_track.campaign import spec as campaign_spec
from uav_track.campaign.spec import SpecError
from uav_track.parameter_sets import ParameterSet, ParameterSetError, read_parameter_set, write_parameter_set

EXAMPLES = 300
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
# A hang, not a slow input: a spec at the run cap takes seconds to enumerate, and 5 s timed out
# once on a loaded 2-core machine (Hypothesis then reported a FlakyFailure).
PER_INPUT_SECONDS = 60


@contextlib.contextmanager
def time_limit(seconds=PER_INPUT_SECONDS):
    """A hang fails the example instead of the run."""
    def expired(*_):
        raise TimeoutError(f"no answer in {seconds} s")

    old = signal.signal(signal.SIGALRM, expired)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="module")
def scratch():
    with tempfile.TemporaryDirectory(prefix="parser-fuzz-") as d:
        yield Path(d)


def one_line(message: str, path) -> bool:
    return message.startswith(str(path)) and "\n" not in message


# ---- JSON parameter sets -------------------------------------------------------------------

names = st.sampled_from(["ell", "k1", "link.latency", "environment.windEast", "airframe.mass",
                         "trajectory.kind", "controller", "plant", "comment"]) | st.text(max_size=12)
numbers = (st.floats(allow_nan=True, allow_infinity=True) | st.integers()
           | st.integers(min_value=10**300, max_value=10**400) | st.just(-(10**500)))
leaves = st.none() | st.booleans() | numbers | st.text(max_size=10)
json_values = st.recursive(leaves, lambda inner: st.lists(inner, max_size=4)
                           | st.dictionaries(names, inner, max_size=4), max_leaves=20)
sections = st.dictionaries(names, json_values, max_size=6)
documents = st.dictionaries(st.sampled_from(["controller", "plant", "comment", "extra"]),
                            sections | json_values, max_size=4) | json_values


def check_parameter_file(path):
    try:
        with time_limit():
            p = read_parameter_set(str(path))
    except ParameterSetError as e:
        assert one_line(str(e), path), repr(str(e))
        return None
    for section in (p.controller, p.plant):
        for name, value in section.items():
            ok = isinstance(value, (bool, str)) or (isinstance(value, (int, float)) and math.isfinite(value))
            assert ok, (name, value)
    assert isinstance(p.comment, str)
    return p


def test_parameter_set_documents_are_read_or_refused_with_a_message(scratch, figures):
    tried = 0

    @FUZZ
    @given(documents, st.booleans())
    def prop(doc, indent):
        nonlocal tried
        tried += 1
        path = scratch / "set.json"
        path.write_text(json.dumps(doc, indent=2 if indent else None), encoding="utf-8")
        check_parameter_file(path)

    prop()
    figures("parameter-set JSON documents tried", tried)


def fuzz_files(data, path, check) -> int:
    """`check(path)` with `path` holding each byte string Hypothesis draws from `data`; how
    many it tried."""
    tried = 0

    @FUZZ
    @given(data)
    def prop(data):
        nonlocal tried
        tried += 1
        path.write_bytes(data)
        check(path)

    prop()
    return tried


def test_parameter_set_texts_and_bytes_are_read_or_refused_with_a_message(scratch, figures):
    deep = st.integers(1, 5000).map(lambda n: "[" * n + "]" * n)
    wide = st.integers(4290, 4400).map(lambda n: '{"plant": {"x": ' + "9" * n + "}}")
    data = (st.binary(max_size=200) | st.text(max_size=200).map(str.encode)
            | deep.map(str.encode) | wide.map(str.encode)
            | documents.map(lambda d: json.dumps(d)[: len(json.dumps(d)) // 2].encode()))
    figures("parameter-set texts and bytes tried", fuzz_files(data, scratch / "bytes.json", check_parameter_file))


def test_written_parameter_sets_read_back_as_written(scratch, figures):
    tried = 0
    value = (st.booleans() | st.text(max_size=10) | st.floats(allow_nan=False, allow_infinity=False)
             | st.integers(min_value=-(2**63), max_value=2**63))
    section = st.dictionaries(st.text(max_size=12), value, max_size=6)

    @FUZZ
    @given(section, section, st.text(max_size=20))
    def prop(controller, plant, comment):
        nonlocal tried
        tried += 1
        path = scratch / "roundtrip.json"
        written = ParameterSet(controller=controller, plant=plant, comment=comment)
        write_parameter_set(str(path), written)
        back = check_parameter_file(path)
        assert back == written

    prop()
    figures("parameter-set round trips tried", tried)


def test_parameter_files_that_are_not_small_regular_files_are_refused(scratch):
    fifo = scratch / "fifo.json"
    if not fifo.exists():
        os.mkfifo(fifo)
    big = scratch / "big.json"
    with open(big, "wb") as f:
        f.truncate((1 << 20) + 1)
    for path, needle in [("/dev/zero", "is a character device"), (fifo, "is a FIFO"),
                         (scratch, "is a directory"), (big, "larger than the 1048576-byte (1 MiB) limit")]:
        with time_limit(2), pytest.raises(ParameterSetError, match=re.escape(needle)) as e:
            read_parameter_set(str(path))
        assert one_line(str(e.value), path)


# ---- TOML campaign specs -------------------------------------------------------------------


def toml_key(k: str) -> str:
    return json.dumps(k, ensure_ascii=False)


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"


def toml_document(tables: dict) -> str:
    lines = []
    for table, entries in tables.items():
        lines.append(f"[{table}]")
        lines += [f"{toml_key(k)} = {toml_value(v)}" for k, v in entries.items()]
    return "\n".join(lines) + "\n"


text_no_surrogates = st.text(st.characters(exclude_categories=("Cs",)), max_size=10)
parameters = st.sampled_from([
    "plant.environment.windNorth", "plant.environment.windEast", "plant.environment.turbulence",
    "plant.environment.turbulenceSeed", "plant.airframe.mass", "controller.ell", "controller.k1",
    "controller.link.latency", "controller.trajectory.kind", "wind.speed", "wind.from",
    "mismatch.mass", "mismatch.drag", "plant.nothing", "other.x"]) | text_no_surrogates
toml_numbers = (st.floats() | st.integers(min_value=-(2**63), max_value=2**63 - 1)
                | st.sampled_from([0, 1, 2, 1e-12, 1e-300, 10**9, 2**31, 1e300]))
toml_leaves = st.booleans() | toml_numbers | text_no_surrogates
small_numbers = st.sampled_from([0, 1, 2, 3, 0.5, 1e-12, 1e-300, 10**9, 10**18, -1, 2**31 - 1])
factor_specs = st.fixed_dictionaries({}, optional={
    "values": st.lists(toml_leaves, max_size=4),
    "range": st.lists(toml_numbers | small_numbers, min_size=0, max_size=3),
    "count": small_numbers | toml_leaves, "step": small_numbers | toml_numbers,
    "distribution": st.sampled_from(["uniform", "loguniform", "normal", "beta"]),
    "low": toml_numbers, "high": toml_numbers, "mean": toml_numbers, "std": toml_numbers,
}) | st.lists(toml_leaves, max_size=4) | toml_leaves


@st.composite
def campaign_tables(draw, plant_fmu, controller_fmu):
    tables = {"fmus": {"plant": plant_fmu, "controller": controller_fmu}}
    if draw(st.booleans()):
        tables["scenario"] = draw(st.dictionaries(
            st.sampled_from(["step", "duration", "settle", "bound", "other"]),
            toml_numbers | small_numbers | toml_leaves, max_size=4))
    tables["sampling"] = draw(st.fixed_dictionaries({}, optional={
        "method": st.sampled_from(["grid", "random", "lhs", "sobol"]),
        "seed": small_numbers | toml_leaves, "runs": small_numbers | toml_leaves,
        "seed_to": parameters | st.lists(parameters, max_size=2)}))
    if draw(st.booleans()):
        tables["fixed"] = draw(st.dictionaries(parameters, toml_leaves, max_size=3))
    tables["factors"] = draw(st.dictionaries(parameters, factor_specs, max_size=3))
    if draw(st.booleans()):
        tables[draw(st.sampled_from(["name_map", "extra"]))] = draw(
            st.dictionaries(text_no_surrogates, text_no_surrogates | toml_leaves, max_size=2))
    return tables


@st.composite
def near_valid_tables(draw, plant_fmu, controller_fmu):
    """Specs a user would write (known parameters, values in range, small grids and samples),
    one value in four replaced by anything: the reader's checks past the first refusal."""
    wild = lambda good: draw(st.sampled_from([True, True, True, False])) and good or draw(toml_leaves)  # noqa: E731
    method = draw(st.sampled_from(["grid", "random", "lhs"]))
    sampling = {"method": method, "seed": wild(draw(st.integers(0, 2**32)))}
    if method != "grid":
        sampling["runs"] = wild(draw(st.integers(1, 20)))
    real = st.floats(0.0, 2.0)
    forms = {
        "controller.ell": st.fixed_dictionaries({"values": st.lists(real, min_size=1, max_size=3)}),
        "controller.k1": st.builds(lambda lo, d, n: {"range": [lo, lo + d], "count": n},
                                   real, st.floats(0.01, 1.0), st.integers(1, 4)),
        "plant.environment.windEast": st.builds(lambda lo, step: {"range": [lo, lo + 2 * step], "step": step},
                                                st.floats(-6, 0), st.floats(0.5, 3)),
        "plant.environment.turbulenceSeed": st.builds(lambda lo, n: {"range": [lo, lo + n]},
                                                      st.integers(0, 100), st.integers(0, 3)),
        "controller.link.latency": st.builds(lambda lo, d: {"distribution": "uniform", "low": lo, "high": lo + d},
                                             st.floats(0, 2), st.floats(0.1, 1)),
    }
    chosen = draw(st.lists(st.sampled_from(sorted(forms)), min_size=1, max_size=3, unique=True))
    factors = {}
    for name in chosen:
        spec = draw(forms[name])
        if method == "grid" and "distribution" in spec:
            continue
        key = draw(st.sampled_from(sorted(spec)))
        spec[key] = wild(spec[key])
        factors[name] = spec
    if draw(st.booleans()):
        factors["wind.speed"] = {"values": [wild(draw(st.floats(0, 5)))]}
        factors["wind.from"] = {"values": [draw(st.floats(0, 360))]}
        factors.pop("plant.environment.windEast", None)
    if not factors:
        factors["controller.ell"] = {"values": [0.1]}
    tables = {"fmus": {"plant": plant_fmu, "controller": controller_fmu}, "sampling": sampling,
              "factors": factors}
    if draw(st.booleans()):
        tables["scenario"] = {"step": 0.2, "duration": wild(draw(st.floats(1, 600))), "settle": 0.0}
    if draw(st.booleans()):
        tables["fixed"] = {"plant.environment.turbulence": wild(draw(st.booleans()))}
    return tables


@pytest.fixture(scope="module")
def fast_model_descriptions():
    """The FMUs' variables read once (load reads both model descriptions on every call)."""
    original = campaign_spec._variables
    campaign_spec._variables = functools.lru_cache(maxsize=None)(original)
    yield
    campaign_spec._variables = original


def check_spec(path):
    try:
        with time_limit():
            c = campaign_spec.load(str(path))
    except SpecError as e:
        assert one_line(str(e), path), repr(str(e))
        return None
    assert 1 <= len(c.runs) <= campaign_spec.MAX_RUNS
    for run in c.runs:
        for value in (*run.plant.values(), *run.controller.values()):
            assert isinstance(value, (bool, str)) or math.isfinite(value), (value, run)
    assert all(math.isfinite(x) for x in c.scenario.values())
    return c


def test_campaign_specs_are_read_or_refused_with_a_message(scratch, built_fmus, fast_model_descriptions,
                                                            figures):
    plant_fmu, controller_fmu = built_fmus
    tried = accepted = 0

    @FUZZ
    @given(campaign_tables(str(plant_fmu), str(controller_fmu))
           | near_valid_tables(str(plant_fmu), str(controller_fmu)))
    def prop(tables):
        nonlocal tried, accepted
        tried += 1
        path = scratch / "spec.toml"
        path.write_text(toml_document(tables), encoding="utf-8")
        accepted += check_spec(path) is not None

    prop()
    figures("campaign specs tried", tried)
    figures("campaign specs accepted", accepted)
    assert accepted > 0, "no generated spec was valid: the generator explores only refusals"


def test_campaign_spec_texts_are_read_or_refused_with_a_message(scratch, built_fmus, fast_model_descriptions,
                                                                 figures):
    plant_fmu, controller_fmu = built_fmus
    valid = toml_document({"fmus": {"plant": str(plant_fmu), "controller": str(controller_fmu)},
                           "factors": {"wind.speed": {"values": [0, 2]},
                                       "wind.from": {"range": [0, 90], "step": 45}}})

    data = (st.binary(max_size=300)
            | st.tuples(st.integers(0, len(valid)), text_no_surrogates).map(
                lambda a: (valid[: a[0]] + a[1] + valid[a[0]:]).encode())
            | st.integers(0, len(valid)).map(lambda n: valid[:n].encode()))
    figures("campaign spec texts and bytes tried", fuzz_files(data, scratch / "text.toml", check_spec))

"""FMU states: fmi2GetFMUstate/fmi2SetFMUstate roll back bit for bit, serialized states continue
identically in another instance, and damaged blobs are refused (both FMUs)."""

from __future__ import annotations

import ctypes
import math

import pytest
from fmpy import read_model_description

from uav_track.master import FMICallException, Slave
from support import FMI2_ERROR, expect_error, initialized

H = 0.2
HEADER = 66  # magic 8, version 4, GUID 38, length 8, checksum 8 (src/fmi2/serialize.rs)


class Case:
    """An FMU, start values that exercise all of its state, and a deterministic input drive."""

    def __init__(self, path: str, kind: str):
        self.path, self.kind = path, kind
        if kind == "plant":
            # Turbulence on: the noise generator's state must be part of the FMU state too.
            self.start = {"environment.turbulence": True, "environment.windEast": 3.0}
        else:
            self.start = {}

    def drive(self, slave: Slave, k: int) -> None:
        if self.kind == "plant":
            slave.set_many({"command.course": 0.02 * k, "command.altitude": 100.0 + 0.1 * k})
        else:
            slave.set_many({
                "position.north": -60.0 + 3.0 * k,
                "position.east": -40.0 + 2.0 * math.sin(0.1 * k),
                "velocity.east": 0.2 * math.cos(0.1 * k),
                "wind.east": 3.0,
            })

    def run(self, slave: Slave, k0: int, n: int) -> list[list]:
        rows = []
        outputs = slave.names("output")
        for k in range(k0, k0 + n):
            self.drive(slave, k)
            slave.step(H)
            rows.append(slave.get_many(outputs))
        return rows


@pytest.fixture(params=["plant", "controller"])
def case(request, plant_fmu, controller_fmu) -> Case:
    return Case(plant_fmu if request.param == "plant" else controller_fmu, request.param)


def started(case: Case, steps: int = 10, name=None) -> Slave:
    slave = initialized(case.path, case.start, name=name)
    case.run(slave, 0, steps)
    return slave


def test_get_step_set_step_reproduces_bit_for_bit(case):
    with started(case) as s:
        t = s.time
        state = s.get_state()
        first = case.run(s, 10, 50)
        s.set_state(state, time=t)
        second = case.run(s, 10, 50)
        assert second == first  # floats compared with ==
        # A third time, from the same state handle: it is not consumed by fmi2SetFMUstate.
        s.set_state(state, time=t)
        assert case.run(s, 10, 50) == first
        s.free_state(state)
        assert s.errors() == []


def test_the_state_includes_the_inputs_and_the_time(case):
    with started(case) as s:
        inputs = s.names("input")
        t = s.time
        before = s.get_many(inputs)
        state = s.get_state()
        s.set_many({n: v + 1.0 for n, v in zip(inputs, before)})
        s.step(H)
        s.set_state(state)  # time read back from the FMU (fmi2LastSuccessfulTime)
        assert s.time == t
        assert s.get_many(inputs) == before
        s.free_state(state)


def test_an_overwritten_state_handle_holds_the_new_state(case):
    """fmi2GetFMUstate with a previous state passed in overwrites it (FMI 2.0 §2.1.8)."""
    with started(case) as s:
        state = s.get_state()
        case.run(s, 10, 5)
        t = s.time
        s.fmu.fmi2GetFMUstate(s.fmu.component, ctypes.byref(state))
        expected = case.run(s, 15, 20)
        s.set_state(state, time=t)
        assert case.run(s, 15, 20) == expected
        s.free_state(state)


def test_serialized_state_continues_identically_in_a_second_instance(case):
    with started(case, name="first") as first:
        t = first.time
        state = first.get_state()
        blob = first.serialize_state(state)
        assert first.serialize_state(state) == blob  # deterministic
        expected = case.run(first, 10, 50)
        first.free_state(state)
    # The second instance is only instantiated: the state brings parameters, inputs,
    # model and time along.
    with Slave(case.path, "second") as second:
        second.instantiate()
        restored = second.deserialize_state(blob)
        second.set_state(restored, time=t)
        assert case.run(second, 10, 50) == expected
        # Serializing the restored state gives the same bytes.
        second.set_state(restored, time=t)
        assert second.serialize_state(restored) == blob
        second.free_state(restored)
        assert second.errors() == []


def test_blob_layout(case):
    with started(case) as s:
        state = s.get_state()
        blob = s.serialize_state(state)
        s.free_state(state)
    guid = read_model_description(case.path).guid
    assert blob[:8] == b"UTFMUST\0"
    assert blob[12:50].decode() == guid
    assert int.from_bytes(blob[50:58], "little") == len(blob) - HEADER


def good_blob(case: Case) -> tuple[bytes, float]:
    with started(case) as s:
        state = s.get_state()
        blob = s.serialize_state(state)
        s.free_state(state)
        return blob, s.time


def test_truncated_or_padded_blobs_are_refused(case):
    blob, _ = good_blob(case)
    with Slave(case.path) as s:
        s.instantiate()
        for bad in (blob[:-1], blob[: len(blob) // 2], blob[:HEADER], blob[:10], b"", blob + b"\0"):
            expect_error(s, s.deserialize_state, bad,
                         match=r"fmi2DeSerializeFMUstate: serialized state is .*(truncated|shorter|padded)")


def test_a_blob_with_any_one_byte_flipped_is_refused(case):
    blob, t = good_blob(case)
    with Slave(case.path) as s:
        s.instantiate()
        s.initialize(case.start)
        good = s.deserialize_state(blob)  # a state handle that refused blobs must not touch
        accepted = []
        for i in range(len(blob)):
            bad = bytearray(blob)
            bad[i] ^= 0xFF
            try:
                s.fmu.deSerializeFMUstate(bytes(bad), good)
                accepted.append(i)
            except FMICallException as e:
                assert e.status == FMI2_ERROR
        assert accepted == [], f"blobs with byte {accepted[:10]} flipped were accepted"
        assert len(s.errors()) == len(blob)
        assert all(m.startswith("fmi2DeSerializeFMUstate: serialized state") for m in s.errors())
        # The reused handle still holds the good state, and it leaves the error state.
        s.set_state(good, time=t)
        expected_start = s.get_many(s.names("output"))
        with started(case) as reference:
            assert reference.get_many(reference.names("output")) == expected_start
            assert case.run(s, 10, 10) == case.run(reference, 10, 10)
        s.free_state(good)


def test_a_blob_of_the_other_fmu_is_refused(plant_fmu, controller_fmu):
    with initialized(controller_fmu, steps=1) as c:
        state = c.get_state()
        blob = c.serialize_state(state)
        c.free_state(state)
    with initialized(plant_fmu, steps=1) as p:
        expect_error(p, p.deserialize_state, blob,
                     match=r"written by FMU \{.*\}, not by this one")

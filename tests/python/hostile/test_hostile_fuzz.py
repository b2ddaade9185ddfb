"""The random call-sequence fuzzers, each seed in its own process: fuzz_fmi.py on the FMI 2.0 units,
fuzz_fmi3.py on the FMI 3.0 units (the same seeds and call budget)."""

import pytest

from hostile_util import HERE, run_child

# Per version: 4 seeds x 2500 sequences of up to 60 calls over the four FMUs, ~ 450 000 calls,
# a few seconds per seed.
SEEDS = [1, 2, 3, 4]


@pytest.mark.parametrize("fuzzer", ["fuzz_fmi.py", "fuzz_fmi3.py"])
@pytest.mark.parametrize("seed", SEEDS)
def test_fuzz(fmu_env, fuzzer, seed):
    p = run_child(fmu_env, [HERE / fuzzer, "--seed", seed, "--sequences", 2500], timeout=120)
    assert "sequences" in p.stdout, p.stdout

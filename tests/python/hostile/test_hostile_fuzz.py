"""The random call-sequence fuzzer (fuzz_fmi.py), a few seeds, each in its own process."""

import pytest

from hostile_util import HERE, run_child

# 4 seeds x 2500 sequences of up to 60 calls: ~ 450 000 calls, a few seconds.
SEEDS = [1, 2, 3, 4]


@pytest.mark.parametrize("seed", SEEDS)
def test_fuzz(fmu_env, seed):
    p = run_child(fmu_env, [HERE / "fuzz_fmi.py", "--seed", seed, "--sequences", 2500], timeout=120)
    assert "sequences" in p.stdout, p.stdout

"""Independent tasks here or on local processes (models/workers.py run_tasks): every task's
result or exception comes back under its index, whatever the order they finish in."""
import math

import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.workers import run_tasks


@pytest.mark.parametrize("workers", [1, 2])
def test_each_task_returns_its_result_or_its_exception(workers):
    out = {i: (result, error) for i, result, error in run_tasks(math.sqrt, [4.0, -1.0, 9.0], workers=workers)}
    assert set(out) == {0, 1, 2}
    assert out[0] == (2.0, None) and out[2] == (3.0, None)  # sqrt(4), sqrt(9)
    assert out[1][0] is None and isinstance(out[1][1], ValueError)  # sqrt(-1): math domain error, the others run


def test_no_task_starts_no_worker_and_bad_counts_are_refused():
    assert list(run_tasks(math.sqrt, [], workers=2)) == []
    with pytest.raises(SqueezeRollError, match=r"workers must be an integer >= 1; given 0"):
        list(run_tasks(math.sqrt, [1.0], workers=0))

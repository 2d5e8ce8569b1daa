from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"


@pytest.fixture
def cases_dir() -> Path:
    return CASES


def bar_not_met(numbers: str):
    """The one convention for a bar the method does not yet meet: a strict xfail that states the
    measured numbers (VALIDATION.md has the figures), so that `make validate` passes while the bar
    stays unmet and fails, naming the bar, the day it is met."""
    return pytest.mark.xfail(strict=True, reason=f"bar not met: {numbers}")

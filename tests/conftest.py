from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"


@pytest.fixture
def cases_dir() -> Path:
    return CASES


def bar_not_met(numbers: str):
    """The one convention for a bar the method does not yet meet: a strict xfail that states the
    measured numbers (VALIDATION.md has the figures), so that the suite passes while the bar stays
    unmet and fails, naming the bar, the day it is met. It marks a test that checks that bar alone
    (a decorator), or one parameter of it (`pytest.param(..., marks=bar_not_met(...))`, `spacings`);
    every other check of the same run is a test of its own, so an unmet bar hides none of them."""
    return pytest.mark.xfail(strict=True, reason=f"bar not met: {numbers}")


def spacings(values, unmet: dict | None = None) -> list:
    """Parameters dx (ids dx0.01, ...) for a bar checked at several spacings: those in `unmet` carry
    `bar_not_met` with their numbers."""
    unmet = unmet or {}
    return [pytest.param(dx, id=f"dx{dx}", marks=[bar_not_met(unmet[dx])] if dx in unmet else [])
            for dx in values]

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


def once_per_key(build):
    """get(key) -> build(key), built the first time a key is asked for: a module's runs, one per
    spacing or variant, shared by the tests of each bar."""
    runs = {}

    def get(key):
        if key not in runs:
            runs[key] = build(key)
        return runs[key]
    return get


def spacings(values, unmet: dict | None = None) -> list:
    """Parameters dx (ids dx0.01, ...) for a bar checked at several spacings: those in `unmet` carry
    `bar_not_met` with their numbers."""
    unmet = unmet or {}
    return [pytest.param(dx, id=f"dx{dx}", marks=[bar_not_met(unmet[dx])] if dx in unmet else [])
            for dx in values]


# -- the validation report: `make validate` runs the bars and writes VALIDATION.md's opening table ----
# A test of a bar carries `@pytest.mark.bar(case=..., quantity=..., reference=..., bar=..., command=...)`
# and records what it measured with the builtin `record_property("ours", "...")`. With
# `--bar-report PATH` the session writes every such test's row (met: passed; not met: a strict xfail
# of `bar_not_met`) to PATH as JSON; tests/validation/report.py renders it into VALIDATION.md.

def pytest_addoption(parser):
    parser.addoption("--bar-report", default=None, help="write the rows of the bar tests run to this JSON file")


def pytest_configure(config):
    config.addinivalue_line("markers", "bar(case, quantity, reference, bar, command): a validated quantity, "
                            "a row of VALIDATION.md's opening table")
    config._bar_rows = []


def pytest_runtest_makereport(item, call):
    marker = item.get_closest_marker("bar")
    if marker is None or call.when != "call":
        return
    props = dict(item.user_properties)
    xfail = item.get_closest_marker("xfail")
    if call.excinfo is None:
        met = "yes"
    elif xfail is not None and call.excinfo.errisinstance(AssertionError):
        met = "no"
    else:
        met = "error"
    row = dict(marker.kwargs)
    spacing = getattr(item, "callspec", None) and item.callspec.params.get("dx")
    if spacing:
        row["case"] += f", dx {spacing}"
    row.update(test=item.nodeid, ours=str(props.get("ours", "")), met=met)
    item.config._bar_rows.append(row)


def pytest_sessionfinish(session, exitstatus):
    import json

    path = session.config.getoption("--bar-report")
    if path and session.config._bar_rows:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        rows = sorted(session.config._bar_rows, key=lambda r: r["test"])
        Path(path).write_text(json.dumps(rows, indent=1) + "\n")

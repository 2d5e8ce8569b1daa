"""Property-based tests of the case loader and the --set parser: any input is accepted or refused
with a CaseError naming what is wrong; never another exception, never a traceback."""

from __future__ import annotations

import functools
import string
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from tests.conftest import CASES
from wcsph_spim.case.loader import load_case
from wcsph_spim.cli import app
from wcsph_spim.errors import CaseError

SHIPPED = sorted(CASES.glob("*.yaml"))
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
SLOW_SETTINGS = settings(max_examples=1500, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def fast_and_slow(**strategies):
    """The same property twice: 150 examples in the fast suite, 1,500 under the slow marker."""
    def make(body):
        @functools.wraps(body)
        def fast(*args, **kwargs):
            return body(*args, **kwargs)

        @functools.wraps(body)
        def slow(*args, **kwargs):
            return body(*args, **kwargs)

        return SETTINGS(given(**strategies)(fast)), pytest.mark.slow(SLOW_SETTINGS(given(**strategies)(slow)))
    return make

leaf = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12),
                 st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12))
values = st.recursive(leaf, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                      st.dictionaries(st.text(string.ascii_lowercase + "_", max_size=10),
                                                                      inner, max_size=4)), max_leaves=8)


def leaf_paths(data, prefix=()):
    """Every path to a value in a parsed case (dict keys and list indices)."""
    if isinstance(data, dict):
        items = data.items()
    elif isinstance(data, list):
        items = enumerate(data)
    else:
        yield prefix
        return
    yield prefix
    for k, v in items:
        yield from leaf_paths(v, prefix + (str(k),))


def check(call) -> None:
    try:
        call()
    except CaseError as exc:
        assert str(exc).strip(), "a refusal must say why"


def override_of_a_real_field(case, data, value):
    parsed = yaml.safe_load(case.read_text())
    path = data.draw(st.sampled_from([p for p in leaf_paths(parsed) if p]))
    text = ".".join(path) + "=" + yaml.safe_dump(value, default_flow_style=True, width=10**6).strip()
    if text.endswith("..."):
        text = text[:-3].strip()
    check(lambda: load_case(case, [text]))


def override_text(case, text):
    check(lambda: load_case(case, [text]))


def case_file_with_any_value_anywhere(tmp_path_factory, data, value):
    case = data.draw(st.sampled_from(SHIPPED))
    parsed = yaml.safe_load(case.read_text())
    path = data.draw(st.sampled_from([p for p in leaf_paths(parsed) if p]))
    node = parsed
    for key in path[:-1]:
        node = node[int(key)] if isinstance(node, list) else node[key]
    node[int(path[-1]) if isinstance(node, list) else path[-1]] = value
    target = tmp_path_factory.mktemp("c") / case.name
    target.write_text(yaml.safe_dump(parsed))
    check(lambda: load_case(target))


def file_text(tmp_path_factory, text):
    target = tmp_path_factory.mktemp("c") / "case.yaml"
    target.write_text(text, encoding="utf-8")
    check(lambda: load_case(target))


(test_any_override_of_a_real_field_is_accepted_or_refused_by_name,
 test_any_override_of_a_real_field_is_accepted_or_refused_by_name_1500_examples) = fast_and_slow(
    case=st.sampled_from(SHIPPED), data=st.data(), value=values)(override_of_a_real_field)
(test_any_override_text_is_accepted_or_refused,
 test_any_override_text_is_accepted_or_refused_1500_examples) = fast_and_slow(
    case=st.sampled_from(SHIPPED), text=st.text(max_size=40))(override_text)
(test_a_case_file_with_any_value_anywhere_is_accepted_or_refused,
 test_a_case_file_with_any_value_anywhere_is_accepted_or_refused_1500_examples) = fast_and_slow(
    data=st.data(), value=values)(case_file_with_any_value_anywhere)
(test_any_file_text_is_accepted_or_refused,
 test_any_file_text_is_accepted_or_refused_1500_examples) = fast_and_slow(
    text=st.text(max_size=200))(file_text)


@settings(max_examples=25, deadline=None)
@given(text=st.text(max_size=30))
def test_validate_exits_0_or_2_without_a_traceback(text):
    result = CliRunner().invoke(app, ["validate", str(CASES / "dam_break.yaml"), "--set", text])
    assert result.exit_code in (0, 2), (result.output, result.exception)   # 1 would be an uncaught exception
    assert "Traceback" not in result.output

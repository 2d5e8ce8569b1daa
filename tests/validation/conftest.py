"""Bars a validation run does not yet meet at some dx: `@pytest.mark.unmet_at(dx_values, numbers)` on
a test, and the `unmet_bar` fixture turns it into a strict xfail stating the numbers at those dx
(tests/conftest.py::bar_not_met), so that `make validate` passes while a bar is unmet and fails,
naming it, once it is met."""

import pytest

from tests.conftest import bar_not_met


def pytest_configure(config):
    config.addinivalue_line("markers", "unmet_at(dx_values, numbers): a bar not met at these dx, with the numbers")


@pytest.fixture
def unmet_bar(request):
    """Call with the run's dx before asserting the bar."""
    def mark(dx: float) -> None:
        marker = request.node.get_closest_marker("unmet_at")
        if marker is not None and dx in marker.args[0]:
            request.node.add_marker(bar_not_met(marker.args[1]))
    return mark

"""Shared test setup: a non-interactive matplotlib backend and seeded generators."""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

# Notebooks under tests/fixtures are inputs (e.g. broken submissions), not tests.
collect_ignore_glob = ["fixtures/*"]


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


@pytest.fixture(autouse=True)
def _numpy_print_options():
    """Code a test runs in this process (a student's submission, say) may change how numpy
    prints; put it back, so later tests and doctests see numpy's defaults."""
    saved = np.get_printoptions()
    yield
    np.set_printoptions(**saved)

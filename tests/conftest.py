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

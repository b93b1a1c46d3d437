import os

import matplotlib
import numpy as np
import pytest
from hypothesis import settings

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")

# CI runs the fuzzers on a fixed sequence of examples, so that a green run stays green; a local
# run explores new examples each time (and keeps the failures it finds in .hypothesis/).
settings.register_profile("ci", derandomize=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture
def series():
    """A force/current series with some low forces and a contact loss (deterministic)."""
    k = np.arange(50_000)
    force = 100.0 + 80.0 * np.sin(k * 0.0131) + 20.0 * np.sin(k * 0.21)
    force[1234] = -3.0
    current = 300.0 + 40.0 * np.cos(k * 0.0007)
    return force, current

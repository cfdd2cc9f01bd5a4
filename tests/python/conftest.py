"""Shared fixtures: fixed seeds only, so every run sees the same numbers."""

import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(20240601)

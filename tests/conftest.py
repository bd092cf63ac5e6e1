"""Shared test helpers: small scenarios that run in a fraction of a second."""
import os
import warnings

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(autouse=True)
def _no_stray_railedu_warnings():
    """RailEduWarnings must be asked for (pytest.warns) or they fail the test."""
    from railedu.errors import RailEduWarning
    with warnings.catch_warnings():
        warnings.simplefilter("error", RailEduWarning)
        yield

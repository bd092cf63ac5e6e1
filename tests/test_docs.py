"""Every scenario key is documented (a key missing from docs/scenario.md fails here)."""
import re
from pathlib import Path

from railedu import scenario


def test_every_scenario_key_is_documented():
    text = Path("docs/scenario.md").read_text()
    keys = (scenario._TRACK_KEYS | scenario._RAIL_KEYS | scenario._LAYER_KEYS | scenario._DEFECT_KEYS
            | scenario._MOTION_KEYS | scenario._CONTACT_KEYS | scenario._IRR_KEYS | scenario._FLAT_KEYS
            | scenario._SOLVER_KEYS | scenario._SENSOR_KEYS)
    missing = sorted(k for k in keys if not re.search(rf"(?<![A-Za-z_]){k}(?![A-Za-z_])", text))
    assert not missing, missing

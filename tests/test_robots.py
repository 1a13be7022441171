"""The bundled machines: structure, frames, axis letters, travel, README entries."""

from __future__ import annotations

import numpy as np
import pytest
from _machines_helpers import NEW_MACHINES, ROBOTS, urdf

import urdf_accuracy as ua

EXPECTED = {
    "table_table_5axis": {
        "X": "tool",
        "Z": "tool",
        "Y": "workpiece",
        "A": "workpiece",
        "C": "workpiece",
    },
    "head_table_5axis": {"X": "workpiece", "C": "workpiece", "Y": "tool", "Z": "tool", "B": "tool"},
    "hmc_4axis": {"X": "tool", "Y": "tool", "Z": "workpiece", "B": "workpiece"},
    "lathe_2axis": {"C": "workpiece", "Z": "tool", "X": "tool"},
}


@pytest.mark.parametrize("name", NEW_MACHINES)
def test_machine_units_letters_and_chains(name):
    machine = ua.load_machine(urdf(name), sidecar=False)
    assert machine.tool == "tool" and machine.workpiece == "workpiece"
    chains = {u.name: u.chain for u in machine.units}
    assert chains == EXPECTED[name]
    # every joint is named after its axis, and the letter is found from the geometry
    assert all(u.axis_letter == u.name for u in machine.units)
    assert len(machine.parameters) == 6 * machine.n_units
    assert all(
        p.iso_name == f"E{'XYZABC'['dx dy dz da db dg'.split().index(p.component)]}{p.unit}"
        for p in machine.parameters
    )


@pytest.mark.parametrize("name", NEW_MACHINES)
def test_machine_is_documented_and_has_primitive_visuals(name):
    readme = (ROBOTS / "README.md").read_text()
    assert f"`{name}.urdf`" in readme
    text = urdf(name).read_text()
    assert "<mesh" not in text and "<box" in text


def test_travel_and_dimensions():
    tt = ua.load_machine(urdf("table_table_5axis"), sidecar=False)
    assert tt.unit("X").lower == pytest.approx(-0.25) and tt.unit("X").upper == pytest.approx(0.25)
    assert np.degrees(tt.unit("A").lower) == pytest.approx(-120, abs=1e-5)
    assert tt.unit("C").kind == "continuous"
    # at home the tool tip is 290 mm above the part zero, offset by the part's 50/30 mm
    p = ua.tool_placement(tt).translation
    assert p == pytest.approx([-0.05, -0.03, 0.29])
    lathe = ua.load_machine(urdf("lathe_2axis"), sidecar=False)
    assert ua.tool_placement(lathe).translation == pytest.approx([0.05, 0.0, 0.2])
    # turning the spindle C turns the part under the tool: the tool point keeps its radius
    p = ua.tool_placement(lathe, {"C": "90deg"}).translation
    assert p == pytest.approx([0.0, -0.05, 0.2])

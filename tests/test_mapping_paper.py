"""The paper's formulation: its reported design's objectives, feasibility and dominance."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from urdf_accuracy import load_errors, load_machine, map_accuracy
from urdf_accuracy.exceptions import MappingConfigError

ROBOTS = Path(__file__).resolve().parents[1] / "robots"

# The paper's Table 1, x1..x24 in mm and rad, six per unit: dx dy dz da db dg.
TABLE_1 = [
    0.00154, 0.00166, 0.00364, 0.00151, 0.00095, 0.00071,
    0.00230, 0.00106, 0.00042, 0.00011, 0.00012, 0.00013,
    0.00264, 0.00074, 0.00063, 0.00033, 0.00010, 0.00016,
    0.00125, 0.00322, 0.00232, 0.00101, 0.00191, 0.00066,
]  # fmt: skip


def paper_objectives(x: list[float]) -> tuple[float, float, float]:
    """f1, f2 and m_E written out as the paper prints them (independent of the package)."""
    x = [None, *x]  # 1-based as in the paper
    t_x = x[1] * x[4] + x[7] * x[10] + x[13] * x[16] + x[19] * x[22]
    t_y = x[2] * x[5] + x[8] * x[11] + x[14] * x[17] + x[20] * x[23]
    t_z = x[3] * x[6] + x[9] * x[12] + x[15] * x[18] + x[21] * x[24]
    t_a = x[4] + x[10] + x[16] + x[22]
    t_b = x[5] + x[11] + x[17] + x[23]
    t_g = x[6] + x[12] + x[18] + x[24]
    m_E = math.sqrt(t_a**2 + t_b**2 + t_g**2)
    f1 = (t_x + t_y + t_z) / m_E
    f2 = 0.0
    for j in (0, 6, 12, 18):
        v, w = x[j + 1 : j + 4], x[j + 4 : j + 7]
        e = sum(a * b for a, b in zip(v, w, strict=True)) / math.sqrt(sum(b * b for b in w))
        f2 += 1.2 * math.exp(-e / 1.6)
    return f1, f2, m_E


@pytest.fixture(scope="module")
def pallet():
    return load_machine(ROBOTS / "pallet_changer.urdf")


def test_paper_design_objectives(pallet):
    result = map_accuracy(pallet, "paper", gen=2)
    f1, f2, m_E = paper_objectives(TABLE_1)
    assert round(f1, 5) == 0.00369 and round(f2, 5) == 4.79088  # the figures
    design = result.paper_design
    assert design.objectives["f1"] == pytest.approx(f1, rel=1e-12)
    assert design.objectives["cost"] == pytest.approx(f2, rel=1e-12)
    assert design.measures["m_E"] == pytest.approx(m_E, rel=1e-12)
    # The e row of Table 1 (to within 0.00003 mm), in mm.
    e = [u.value for u in design.units]
    assert e == pytest.approx([0.00338, 0.00207, 0.00275, 0.00396], abs=3e-5)
    assert [u.value_unit for u in design.units] == ["mm"] * 4


def test_paper_design_matches_the_errors_file(pallet):
    # robots/pallet_changer_errors.toml holds the same design with units; in SI here.
    si = load_errors(pallet, ROBOTS / "pallet_changer_errors.toml")
    in_paper_units = [v / 1e-3 if i % 6 < 3 else v for i, v in enumerate(si)]
    assert in_paper_units == pytest.approx(TABLE_1, rel=1e-12)


@pytest.mark.parametrize("seed", range(10))
def test_front_is_feasible_and_dominates_the_paper(pallet, seed):
    result = map_accuracy(pallet, "paper", seed=seed)
    assert result.settings["pop"] == 16 and result.settings["gen"] == 30
    assert result.evaluations <= 16 * 30
    f1_paper, f2_paper, _ = paper_objectives(TABLE_1)
    front = result.front
    assert front
    for design in front:
        x = [design.variables[name] for name in result.parameter_names]
        assert all(0.0 <= v <= 0.005 for v in x)
        assert all(v >= 1e-9 for v in x[3::6] + x[4::6] + x[5::6])  # angles: open bound 0
        f1, f2, m_E = paper_objectives(x)
        assert m_E <= 0.005 + 1e-15
        assert design.objectives["f1"] == pytest.approx(f1, rel=1e-9)
        assert design.objectives["cost"] == pytest.approx(f2, rel=1e-12)
    assert any(d.objectives["f1"] < f1_paper and d.objectives["cost"] < f2_paper for d in front)


def test_axial_f1_is_eq12_of_the_first_order_twist(pallet):
    result = map_accuracy(pallet, "paper", f1="axial", gen=3)
    for design in result.front:
        x = np.array([design.variables[n] for n in result.parameter_names]).reshape(4, 6)
        v, w = x[:, :3].sum(0), x[:, 3:].sum(0)  # every frame at the origin: J = [I I I I]
        m_E = np.linalg.norm(w)
        assert design.objectives["f1"] == pytest.approx(abs(v @ w) / m_E, rel=1e-9)
        assert design.measures["d_E"] == pytest.approx(v @ w / m_E, rel=1e-9)
        assert design.measures["m_E"] == pytest.approx(m_E, rel=1e-12)


def test_paper_angles_need_a_positive_lower_bound(pallet):
    with pytest.raises(MappingConfigError, match=r"angle bounds.*positive lower bound"):
        map_accuracy(pallet, "paper", bounds={"angle": (0, "0.005rad")})


def test_cheapest_selection_and_same_seed_same_result(pallet):
    a = map_accuracy(pallet, "paper", seed=4, select="cheapest")
    b = map_accuracy(pallet, "paper", seed=4, select="cheapest")
    assert np.array_equal(a.pareto_front, b.pareto_front)
    assert a.selected.objectives["cost"] == min(d.objectives["cost"] for d in a.front)


def test_random_sampling_can_end_without_a_feasible_design(pallet):
    # Plain uniform sampling: seed 4 never reaches m_E <= 0.005 in 30 generations.
    with pytest.raises(MappingConfigError, match=r"sampling: NSGA-II ended 30 generations"):
        map_accuracy(pallet, "paper", seed=4, sampling="random")


def test_m_E_on_a_machine_with_lever_arms_is_the_first_order_rotation():
    from urdf_accuracy import error_jacobian

    vmc = load_machine(ROBOTS / "vmc_3axis.urdf")
    pose = {"X": "100mm", "Y": "-50mm", "Z": "200mm"}
    result = map_accuracy(vmc, "paper", positions=pose, gen=3)
    J = error_jacobian(vmc, vmc.configuration(pose))
    for design in result.front:
        x = np.array([design.variables[n] for n in result.parameter_names])
        si = np.where(np.arange(18) % 6 < 3, x * 1e-3, x)  # mm -> m
        twist = J @ si
        assert design.measures["m_E"] == pytest.approx(np.linalg.norm(twist[3:]), rel=1e-12)
        v_mm = twist[:3] * 1e3
        d_E = v_mm @ twist[3:] / np.linalg.norm(twist[3:])
        assert design.measures["d_E"] == pytest.approx(d_E, rel=1e-9)
        assert design.measures["m_E"] <= 0.005
    assert result.settings["positions"] == {"X": 0.1, "Y": -0.05, "Z": 0.2}

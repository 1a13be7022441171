"""``urdf-accuracy map`` and the bad-input errors of the mapping."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from urdf_accuracy import load_machine, map_accuracy
from urdf_accuracy.cli import main
from urdf_accuracy.exceptions import InfeasibleTarget, MappingConfigError, ParameterNotFound

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
PALLET = str(ROBOTS / "pallet_changer.urdf")
VMC = str(ROBOTS / "vmc_3axis.urdf")


@pytest.fixture(scope="module")
def vmc():
    return load_machine(VMC)


def test_paper_cli_prints_the_papers_design_beside_the_result(capsys):
    assert main(["map", PALLET, "--formulation", "paper", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "the paper's design (Table 1)  0.003690  4.79088" in out
    assert "population 16, 30 generations, seed 0" in out
    assert "dx (µm)" in out and "da (µrad)" in out and "e (µm)" in out
    assert "dominate the paper's design" in out


def test_paper_json_schema(capsys):
    assert main(["map", PALLET, "--formulation", "paper", "--json", "--seed", "2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["formulation"] == "paper"
    assert doc["settings"]["seed"] == 2 and doc["settings"]["pop"] == 16
    front = doc["front"]
    assert front and set(front[0]["objectives"]) == {"f1", "cost"}
    assert len(front[0]["variables"]) == 24 and "A1.dx" in front[0]["variables"]
    selected = doc["selected"]
    assert {"objectives", "variables", "units"} <= set(selected)
    assert [u["name"] for u in selected["units"]] == ["A1", "A2", "A3", "A4"]
    assert selected["units"][0]["component_units"]["dx"] == "mm"
    assert doc["evaluations"] == 480
    assert doc["paper_design"]["objectives"]["f1"] == pytest.approx(0.00369, abs=5e-6)
    assert "poses" not in doc and "reference" not in doc


def test_tolerance_cli_writes_json_csv_and_plot(tmp_path, capsys):
    out_json, out_csv, plot = tmp_path / "r.json", tmp_path / "r.csv", tmp_path / "f.png"
    args = ["map", VMC, "--target", "15um", "--pop", "40", "--gen", "15", "--poses", "5"]
    assert main([*args, "--out", str(out_json), "--plot", str(plot), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "Hypervolume of the NSGA-II front / exact front" in text
    assert "share (µm)" in text and "dx (µm)" in text and "da (µrad)" in text
    doc = json.loads(out_json.read_text())
    assert {
        "formulation",
        "settings",
        "front",
        "selected",
        "evaluations",
        "poses",
        "reference",
        "hypervolume_ratio",
    } <= set(doc)
    assert set(doc["front"][0]["objectives"]) == {"cost", "accuracy"}
    assert all(d["objectives"]["accuracy"] <= 15e-6 * (1 + 1e-12) for d in doc["front"])
    assert len(doc["poses"]) == 8 + 5 and set(doc["poses"][0]) == {"X", "Y", "Z"}
    assert doc["settings"]["target"] == pytest.approx(15e-6)
    assert 0 < doc["hypervolume_ratio"] <= 1.01
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main([*args, "--out", str(out_csv), "--quiet"]) == 0
    mark, *rows = list(csv.reader(out_csv.open()))
    assert mark == ["# written by urdf_accuracy"]
    assert rows[0][:4] == ["design", "selected", "cost [cost units]", "accuracy [m]"]
    assert "X.dx [m]" in rows[0] and "X.da [rad]" in rows[0]
    assert len(rows) - 1 == len(doc["front"])
    assert sum(int(r[1]) for r in rows[1:]) == 1


def test_same_seed_same_json(capsys):
    args = ["map", VMC, "--pop", "20", "--gen", "5", "--poses", "3", "--json", "--seed", "5"]
    main(args)
    first = json.loads(capsys.readouterr().out)
    main(args)
    second = json.loads(capsys.readouterr().out)
    first.pop("wall_time"), second.pop("wall_time")
    first["provenance"].pop("date"), second["provenance"].pop("date")  # the run's date
    assert first == second


def test_config_file_sets_cost_per_unit(tmp_path, vmc):
    config = tmp_path / "cost.toml"
    config.write_text(
        '[cost.length]\na = 1\nb = "10um"\n[cost.Z.angle]\na = 5\nb = "2urad"\n'
        '[cost."X.dx"]\na = 3\n[bounds]\nlength = ["0.5um", "40um"]\n'
    )
    from urdf_accuracy.mapping import read_mapping_config

    content = read_mapping_config(config)
    result = map_accuracy(
        vmc, cost=content["cost"], bounds=content["bounds"], pop=12, gen=2, poses=2
    )
    a, b = result.settings["cost_a"], result.settings["cost_b"]
    assert a["X.dx"] == 3 and b["X.dx"] == pytest.approx(10e-6)
    assert a["Z.da"] == 5 and b["Z.da"] == pytest.approx(2e-6)
    assert a["Y.da"] == 1 and b["Y.da"] == pytest.approx(20e-6)  # the default
    assert result.settings["lower"]["Y.dz"] == pytest.approx(0.5e-6)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (
            {"cost": {"length": {"a": 0}}},
            MappingConfigError,
            r"cost a of length parameters.*positive",
        ),
        ({"cost": {"angle": {"b": "-2urad"}}}, MappingConfigError, r"cost b of angle.*positive"),
        ({"cost": {"X": {"length": {"b": "0um"}}}}, MappingConfigError, r"cost b of length.*of X"),
        ({"cost": {"X.dq": {"a": 2}}}, ParameterNotFound, r"'X.dq'.*Did you mean .*'X.dx'"),
        ({"cost": {"Q": {"length": {"a": 2}}}}, ParameterNotFound, r"'Q'"),
        ({"cost": {"length": {"c": 2}}}, MappingConfigError, r"unknown key.*'c'"),
        ({"bounds": {"length": ("50um", "1um")}}, MappingConfigError, r"'50um' is above.*'1um'"),
        (
            {"bounds": {"angle": ("1um", "5urad")}},
            MappingConfigError,
            r"angle bounds: '1um' is an? length but an? angle",
        ),
        ({"bounds": {"size": (0, 1)}}, MappingConfigError, r"unknown kind 'size'"),
        ({"target": "-5um"}, MappingConfigError, r"target.*positive"),
        ({"target": "5urad"}, MappingConfigError, r"an angle but a length"),
        ({"pop": 0}, MappingConfigError, r"population.*positive"),
        ({"select": "best"}, MappingConfigError, r"select: valid choices: cheapest, knee"),
        ({"seed": -1}, MappingConfigError, r"seed: must be a whole number >= 0"),
        ({"mutation_prob": 1.5}, MappingConfigError, r"mutation probability: must be a number"),
        ({"crossover_eta": 0}, MappingConfigError, r"crossover eta: must be a positive"),
        (
            {"formulation": "magic"},
            MappingConfigError,
            r"no formulation .magic.; valid: paper, tolerance",
        ),
    ],
)
def test_bad_settings(vmc, kwargs, error, match):
    with pytest.raises(error, match=match):
        map_accuracy(vmc, **{"pop": 8, "gen": 2, "poses": 1, **kwargs})


def test_infeasible_target_gives_the_best_reachable(vmc):
    with pytest.raises(
        InfeasibleTarget, match=r"best reachable, at the tightest bounds, is 5\.1 µm"
    ) as info:
        map_accuracy(vmc, target="4um", poses=2)
    # By hand: at the tightest bounds (1 um, 1 urad; the free Y.dg and Z.dg at 100 urad) the
    # worst axis is y: three 1 um straightness errors and the angles times their arms.
    assert info.value.best == pytest.approx(5.1e-6, rel=1e-9) and info.value.target == 4e-6
    with pytest.raises(InfeasibleTarget, match=r"orientation accuracy target"):
        map_accuracy(vmc, orientation_target="1urad", poses=2)


def test_infeasible_paper_target():
    machine = load_machine(PALLET)
    with pytest.raises(InfeasibleTarget, match=r"m_E.*0\.0207846"):
        map_accuracy(machine, "paper", bounds={"angle": ("0.003rad", "0.005rad")})


def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, capsys):
    assert main(["map", VMC, "--target", "1um", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "best reachable" in err
    assert main(["map", VMC, "--length-bounds", "5um"]) == 2
    assert "write LOW,HIGH" in capsys.readouterr().err
    assert main(["map", VMC, "--out", VMC]) == 2
    assert "vmc_3axis.urdf: --out must end in .json or .csv" in capsys.readouterr().err
    assert main(["map", VMC, "--out", str(tmp_path / "x.txt")]) == 2
    assert "--out must end in .json or .csv" in capsys.readouterr().err
    bad = tmp_path / "c.toml"
    bad.write_text("[cost]\nnope = 1\n")
    assert main(["map", VMC, "--config", str(bad), "--pop", "8", "--gen", "2"]) == 2
    err = capsys.readouterr().err
    assert "c.toml: cost configuration: unknown error parameter 'nope'" in err
    bad.write_text("[weights]\n")
    assert main(["map", VMC, "--config", str(bad)]) == 2
    assert "unknown table(s) ['weights']" in capsys.readouterr().err


def test_progress_goes_to_stderr(monkeypatch, capsys):
    from urdf_accuracy.mapping import _nsga

    monkeypatch.setattr(_nsga, "PROGRESS_DELAY", 0.0)
    map_accuracy(PALLET, "paper", progress=True)
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "\rNSGA-II: generation 30/30, 480 evaluations, " in captured.err
    assert captured.err.endswith(" s\n")
    assert "\rNSGA-II: generation 1/30" in captured.err
    map_accuracy(PALLET, "paper", progress=False)
    assert capsys.readouterr().err == ""


def test_cli_never_writes_over_a_measured_table(capsys):
    # The measured sidecar names robots/table_table_5axis_X.csv: a CSV, like --out's files.
    table = ROBOTS / "table_table_5axis_X.csv"
    before = table.read_bytes()
    sidecar = str(ROBOTS / "table_table_5axis_measured.accuracy.toml")
    urdf = str(ROBOTS / "table_table_5axis.urdf")
    assert main(["map", urdf, "--sidecar", sidecar, "--out", str(table), "--quiet"]) == 2
    assert "is one of the inputs; not replacing it" in capsys.readouterr().err
    assert table.read_bytes() == before


def test_result_names_parameters_by_iso_230(tmp_path):
    import urdf_accuracy as ua

    machine = ua.load_machine(ROBOTS / "head_table_5axis.urdf")
    result = ua.map_accuracy(
        machine, "tolerance", target="30um", poses=5, pop=20, gen=3, reference_levels=5
    )
    iso = result.to_dict()["iso_names"]
    assert set(iso) == set(machine.parameter_names)
    assert {p.iso_name for p in machine.parameters if p.iso_name} <= set(iso.values())
    assert any(name and "0" in name for name in iso.values())  # location errors, e.g. X0C

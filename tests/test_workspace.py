"""Error maps, contribution ranking and the Monte Carlo check."""

import itertools
import json

import numpy as np
import pytest
from conftest import VMC, joint, links, write_urdf

import urdf_accuracy as ua
from urdf_accuracy.cli import main

TOL = np.tile([2e-6, 1.5e-6, 1e-6, 4e-6, 3e-6, 2e-6], 3)  # m and rad, per unit of the VMC


def test_worst_case_against_brute_force_vertices(rng):
    # A small box: 2 units x 3 components -> 2^6 vertices, first-order tool error at each.
    body = (
        links("bed", "a", "b", "tool")
        + joint("X", "prismatic", "bed", "a")
        + joint("R", "revolute", "a", "b", axis="0 0 1", xyz="0.2 0 0.1")
        + joint("t", "fixed", "b", "tool", xyz="0.3 0.05 -0.1")
    )
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        m = ua.load_machine(write_urdf(Path(tmp), body))
    active = [0, 4, 5, 6, 8, 11]  # X.dx X.db X.dg R.dx R.dz R.dg
    t = np.zeros(12)
    t[active] = rng.uniform(1e-6, 5e-6, 6)
    poses = m.random_positions(rng, 4)
    worst = ua.workspace.worst_case_errors(m, t, poses)
    for i, pose in enumerate(poses):
        q = m.configuration(pose)
        Jp = ua.kinematics.tool_point_jacobian(
            ua.error_jacobian(m, q), ua.tool_placement(m, q).translation
        )
        best = np.zeros(3)
        for signs in itertools.product((-1, 1), repeat=6):
            eps = np.zeros(12)
            eps[active] = np.array(signs) * t[active]
            best = np.maximum(best, np.abs(Jp @ eps))
        np.testing.assert_allclose(worst[i], best, rtol=1e-12)


def test_error_map_given_errors_is_exact(vmc):
    poses = ua.grid_poses(vmc, 3)
    assert len(poses) == 27
    result = ua.error_map(vmc, poses, errors={"X.dg": "10arcsec", "Z.da": "1e-5rad"})
    for pose, e in zip(poses, result.errors, strict=True):
        actual = ua.perturbed_tool_placement(
            vmc, ua.error_vector(vmc, {"X.dg": "10arcsec", "Z.da": "1e-5rad"}), pose
        )
        np.testing.assert_allclose(
            e, actual.translation - ua.tool_placement(vmc, pose).translation, atol=1e-15
        )
    assert result.max_magnitude == pytest.approx(result.magnitude.max())
    assert result.worst_pose == poses[result.worst_index]
    assert result.rms_magnitude <= result.max_magnitude


def test_error_map_worst_case_is_the_accuracy(vmc):
    poses = ua.sample_poses(vmc, 64, seed=3)
    assert poses[0] == {"X": -0.4, "Y": -0.25, "Z": 0.0}  # corners first
    result = ua.error_map(vmc, poses, tolerances=TOL)
    # the worst axis over the poses is the worst case sum_k |J_ik| t_k
    assert result.worst_axis.max() == pytest.approx(
        ua.workspace.worst_case_errors(vmc, TOL, poses).max()
    )


def test_contributions_sum_to_totals(vmc):
    poses = ua.sample_poses(vmc, 50)
    c = ua.contribution_ranking(vmc, TOL, poses)
    worst = ua.workspace.worst_case_errors(vmc, TOL, poses)
    assert c.worst_case.sum() == pytest.approx(worst.max(), rel=1e-12)
    assert c.workspace_worst_case.sum() == pytest.approx(worst.max(axis=1).mean(), rel=1e-12)
    q = vmc.configuration(c.worst_pose)
    Jp = ua.kinematics.tool_point_jacobian(
        ua.error_jacobian(vmc, q), ua.tool_placement(vmc, q).translation
    )
    row = Jp["xyz".index(c.worst_axis)] * TOL
    assert c.rss.sum() == pytest.approx(np.sqrt((row**2).sum()), rel=1e-12)
    assert sum(c.by_unit(c.worst_case).values()) == pytest.approx(c.worst_case.sum())
    ranked = c.ranking()
    assert ranked[0][1] == max(c.worst_case) and ranked == sorted(ranked, key=lambda r: -r[1])


def test_monte_carlo_yield(vmc):
    poses = ua.sample_poses(vmc, 20)
    worst = ua.workspace.worst_case_errors(vmc, TOL, poses).max()
    target = 1.01 * worst  # the allocation meets the target with 1 % to spare
    ok = ua.monte_carlo_check(vmc, TOL, poses, target, samples=500, seed=1, sampling="poses")
    assert ok.yield_ == 1.0
    assert ok.confidence_interval[0] > 0.999
    assert ok.first_order_worst_case == pytest.approx(worst)
    assert ok.percentiles["max"] <= worst * 1.001
    assert ok.rss_estimate < worst
    loose = ua.monte_carlo_check(vmc, 3 * TOL, poses, target, samples=500, seed=1, sampling="poses")
    assert loose.yield_ < 0.9
    normal = ua.monte_carlo_check(
        vmc, TOL, poses, target, samples=500, distribution="normal", k=3, seed=1, sampling="poses"
    )
    assert 0.99 < normal.yield_ <= 1.0
    with pytest.raises(ua.UrdfAccuracyError, match="unknown distribution 'gauss'"):
        ua.monte_carlo_check(vmc, TOL, poses, target, distribution="gauss")


def _result_file(tmp_path, vmc, formulation="tolerance", scale=1.0, **extra):
    values = {p.name: float(t) * scale for p, t in zip(vmc.parameters, TOL, strict=True)}
    content = {
        "formulation": formulation,
        "settings": {"target": 2e-5},
        "selected": {"variables": values},
    }
    content.update(extra)
    path = tmp_path / "map.json"
    path.write_text(json.dumps(content))
    return path


def test_read_allocation_paper_units(tmp_path, vmc):
    path = _result_file(tmp_path, vmc, formulation="paper", scale=1.0)
    allocation = ua.workspace.read_allocation(vmc, path)
    lengths = [p.index for p in vmc.parameters if p.kind == "length"]
    np.testing.assert_allclose(allocation.tolerances[lengths], TOL[lengths] * 1e-3)
    # the paper's dE bounds |w| (rad) with a value in mm: not a tool position target
    assert allocation.target is None


def test_cli_errormap_and_check(tmp_path, vmc, capsys):
    path = _result_file(
        tmp_path, vmc, poses=[{"X": 0.1, "Y": 0.0, "Z": 0.2}, {"X": -0.4, "Y": 0.25, "Z": 0.5}]
    )
    plot = tmp_path / "map.png"
    assert main(["errormap", str(VMC), "--result", str(path), "--plot", str(plot), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["points"]) == 2 and plot.stat().st_size > 10_000
    expected = ua.workspace.worst_case_errors(
        vmc, TOL, [{"X": 0.1, "Y": 0.0, "Z": 0.2}, {"X": -0.4, "Y": 0.25, "Z": 0.5}]
    )
    assert out["max"]["x"] == pytest.approx(expected[:, 0].max())
    assert main(["check", str(VMC), "--result", str(path), "--samples", "200", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["yield"] == 1.0 and out["target"] == 2e-5 and out["poses"] == 2
    assert (
        main(["check", str(VMC), "--result", str(path), "--samples", "200", "--target", "1um"]) == 0
    )
    text = capsys.readouterr().out
    assert "Yield within target" in text and "(µm)" in text


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["check", str(VMC), "--result", "nothing.json"], "nothing.json: no such file"),
        (["check", str(VMC), "--result", "{path}", "--target", "5"], "has no unit"),
        (["errormap", str(VMC), "--errors", "{errors}", "--grid", "1"], "at least 2 positions"),
    ],
)
def test_cli_bad_input(tmp_path, vmc, capsys, argv, match):
    path = _result_file(tmp_path, vmc)
    errors = tmp_path / "e.toml"
    errors.write_text('"X.dx" = "1um"\n')
    argv = [a.format(path=path, errors=errors) for a in argv]
    assert main(argv) == 2
    assert match in capsys.readouterr().err


def test_allocation_with_unknown_parameter(tmp_path, vmc):
    path = tmp_path / "map.json"
    path.write_text(
        json.dumps({"formulation": "tolerance", "selected": {"variables": {"Q.dx": 1e-6}}})
    )
    with pytest.raises(
        ua.exceptions.ResultFileError,
        match="map.json: parameter 'Q.dx' of the selected design is not a parameter of machine 'vmc_3axis'",
    ):
        ua.workspace.read_allocation(vmc, path)


def test_report_holds_every_section(tmp_path, vmc, capsys):
    front = [
        {"objectives": {"cost": c, "accuracy": a}, "variables": {}}
        for c, a in ((3, 2e-5), (4, 1.2e-5))
    ]
    path = _result_file(tmp_path, vmc, front=front)
    out = tmp_path / "report"
    assert (
        main(
            [
                "report",
                str(VMC),
                "--result",
                str(path),
                "--out",
                str(out),
                "--poses",
                "30",
                "--samples",
                "100",
            ]
        )
        == 0
    )
    assert "report.html" in capsys.readouterr().out
    page = (out / "report.html").read_text()
    for section in (
        "Machine",
        "Function - motion - action tree",
        "Mapped accuracy of each unit",
        "Pareto front",
        "Error map",
        "Contributions",
        "Monte Carlo check",
        "Error screw",
        "Decision",
        "Assumptions",
    ):
        anchor = section.lower().replace(" - ", "-").replace(" ", "-")
        assert f'<h2 id="{anchor}">{section}</h2>' in page
    assert page.count("data:image/png;base64,") == 5  # front, map, contributions, histogram, screw
    assert 'src="http' not in page and "<script" not in page  # self-contained
    assert "(µm)" in page and "Yield within the target of 20.0 µm" in page


@pytest.fixture(scope="module")
def mapped(tmp_path_factory):
    machine = ua.load_machine(VMC)
    result = ua.map_accuracy(
        machine, "tolerance", target="15um", poses=20, pop=40, gen=15, seed=2, reference_levels=20
    )
    path = tmp_path_factory.mktemp("map") / "map.json"
    result.write(path)
    return machine, result, path


def test_error_map_agrees_with_the_mapping(mapped, capsys):
    _, result, path = mapped
    accuracy = result.selected.objectives["accuracy"]
    assert main(["errormap", str(VMC), "--result", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["points"]) == len(result.poses)  # the mapping's own poses
    assert max(out["max"][a] for a in "xyz") == pytest.approx(accuracy, rel=1e-9)


def test_monte_carlo_of_a_mapping_result(mapped, capsys):
    machine, result, path = mapped
    assert main(["check", str(VMC), "--result", str(path), "--samples", "300", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["target"] == pytest.approx(15e-6)
    assert out["yield"] == 1.0  # a feasible worst-case allocation keeps every draw in target
    assert out["percentiles"]["max"] <= result.selected.objectives["accuracy"] * 1.001
    allocation = ua.workspace.read_allocation(machine, path)
    scaled = ua.monte_carlo_check(
        machine, 2.5 * allocation.tolerances, allocation.poses, 15e-6, samples=300
    )
    assert scaled.yield_ < out["yield"]


def test_errormap_contributions(mapped, capsys, tmp_path):
    _, result, path = mapped
    chart = tmp_path / "chart.png"
    assert main(["errormap", str(VMC), "--result", str(path), "--chart", str(chart), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    totals = out["contributions"]["totals"]
    assert totals["worst_case"] == pytest.approx(result.selected.objectives["accuracy"], rel=1e-9)
    shares = [p["worst_case"] for p in out["contributions"]["parameters"]]
    assert sum(shares) == pytest.approx(totals["worst_case"])
    assert chart.stat().st_size > 10_000
    assert main(["errormap", str(VMC), "--result", str(path)]) == 0
    assert "share (%)" in capsys.readouterr().out


def test_chart_needs_a_result(tmp_path, capsys):
    errors = tmp_path / "e.toml"
    errors.write_text('"X.dx" = "1um"\n')
    assert (
        main(["errormap", str(VMC), "--errors", str(errors), "--chart", str(tmp_path / "c.png")])
        == 2
    )
    assert "--chart needs --result" in capsys.readouterr().err
    assert not (tmp_path / "c.png").exists()


def test_result_of_another_machine_is_refused(mapped, pallet, capsys, tmp_path):
    _, _, written = mapped
    # written from Python, the result records its machine's fingerprint: refused first
    with pytest.raises(
        ua.exceptions.MachineMismatchError,
        match="made for another machine model: name 'vmc_3axis' in the result's machine, "
        "'pallet_changer' here",
    ):
        ua.workspace.read_allocation(pallet, written)
    # a file without provenance (an older version's) is refused by its parameters
    content = json.loads(written.read_text(encoding="utf-8"))
    del content["provenance"]
    path = tmp_path / "old.json"
    path.write_text(json.dumps(content), encoding="utf-8")
    with pytest.raises(
        ua.exceptions.ResultFileError, match="not a parameter of machine 'pallet_changer'"
    ):
        ua.workspace.read_allocation(pallet, path)
    hmc = ua.load_machine(VMC.parent / "hmc_4axis.urdf", sidecar=False)
    with pytest.raises(
        ua.exceptions.ResultFileError,
        match=r"no value for 6 parameter\(s\) of machine .*B\.dx.*computed for .*vmc_3axis.urdf",
    ):
        ua.workspace.read_allocation(hmc, path)
    assert (
        main(
            [
                "errormap",
                str(VMC.parent / "hmc_4axis.urdf"),
                "--no-sidecar",
                "--result",
                str(path),
                "--grid",
                "3",
            ]
        )
        == 2
    )
    assert "computed for" in capsys.readouterr().err


def test_outputs_checked_before_work_and_never_replace_user_files(tmp_path, vmc, capsys):
    path = _result_file(tmp_path, vmc)
    base = ["errormap", str(VMC), "--result", str(path), "--grid", "2"]
    cases = [
        (["--plot", str(tmp_path / "none" / "a.png")], "does not exist"),
        (["--plot", str(tmp_path / "a.txt")], "--plot must end in .png"),
        (["--chart", str(path)], "--chart must end in .png"),
    ]
    for extra, match in cases:
        assert main(base + extra) == 2
        assert match in capsys.readouterr().err
    mine = tmp_path / "mine.png"
    mine.write_bytes(b"\x89PNG\r\n\x1a\n not ours")
    assert main([*base, "--plot", str(mine)]) == 2
    assert "was not written by urdf-accuracy; not replacing it" in capsys.readouterr().err
    assert mine.read_bytes().endswith(b"not ours")
    ours = tmp_path / "ours.png"
    assert main([*base, "--plot", str(ours)]) == 0
    assert main([*base, "--plot", str(ours)]) == 0  # a figure of ours may be replaced
    capsys.readouterr()
    folder = tmp_path / "rep"
    folder.mkdir()
    (folder / "report.html").write_text("<html>my notes</html>")
    report = ["report", str(VMC), "--result", str(path), "--poses", "5", "--samples", "10"]
    assert main([*report, "--out", str(folder)]) == 2
    assert "not replacing it" in capsys.readouterr().err
    assert (folder / "report.html").read_text() == "<html>my notes</html>"
    assert main([*report, "--out", str(path)]) == 2
    assert "is a file; give a folder" in capsys.readouterr().err
    fresh = tmp_path / "fresh"
    assert main([*report[:-1], "0", "--out", str(fresh)]) == 2
    assert "--samples must be at least 1" in capsys.readouterr().err and not fresh.exists()
    assert main([*report, "--out", str(fresh)]) == 0
    assert main([*report, "--out", str(fresh)]) == 0  # our own report may be replaced


def test_check_options(tmp_path, vmc, capsys):
    path = _result_file(tmp_path, vmc)
    assert main(["check", str(VMC), "--result", str(path), "--k", "2"]) == 2
    assert "--k applies to --dist normal only" in capsys.readouterr().err
    big = ["--poses", "10000", "--samples", "10000", "--per-pose"]  # machines stream: no limit
    assert main(["check", str(VMC), "--result", str(path), *big]) == 2
    assert "pose-samples; at most 50,000,000" in capsys.readouterr().err
    assert main(["errormap", str(VMC), "--result", str(path), "--grid", "200"]) == 2
    assert "--poses" in capsys.readouterr().err


def test_bad_seed_and_malformed_result(tmp_path, vmc, capsys):
    path = _result_file(tmp_path, vmc)
    for command in ("errormap", "check"):
        assert main([command, str(VMC), "--result", str(path), "--poses", "3", "--seed", "-1"]) == 2
        assert "the seed must be a whole number >= 0, got -1" in capsys.readouterr().err
    for extra, match in (
        ({"settings": "x"}, "'settings' must be a JSON object"),
        ({"poses": [1, 2]}, "'poses' must be a list"),
    ):
        bad = _result_file(tmp_path, vmc, **extra)
        assert main(["check", str(VMC), "--result", str(bad), "--samples", "5"]) == 2
        assert match in capsys.readouterr().err


def test_errors_file_not_utf8(tmp_path, vmc):
    path = tmp_path / "e.toml"
    path.write_bytes(b'"X.dx" = "3\xb5m"\n')  # latin-1 micro sign
    with pytest.raises(ua.exceptions.ErrorsFileError, match="cannot be read as UTF-8 text"):
        ua.load_errors(vmc, path)


def test_tool_errors_in_chunks_equal_one_batch(vmc, rng, monkeypatch):
    from urdf_accuracy.kinematics import _batch

    draws = rng.uniform(-1, 1, (25, 18)) * TOL
    pose = {"X": 0.1, "Y": -0.2, "Z": 0.3}
    whole = ua.kinematics.tool_errors_exact(vmc, draws, [pose])
    monkeypatch.setattr(_batch, "CHUNK", 4)
    chunked = ua.kinematics.tool_errors_exact(vmc, draws, [pose])
    np.testing.assert_array_equal(whole.position, chunked.position)
    np.testing.assert_array_equal(whole.orientation, chunked.orientation)

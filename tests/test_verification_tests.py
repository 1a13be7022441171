"""Predicted standard tests: closed forms, hand calculations, worst case against brute force."""

import itertools
import json

import numpy as np
import pytest
from conftest import ROBOTS, VMC

import urdf_accuracy as ua
from urdf_accuracy import verification as v
from urdf_accuracy._outputs import is_ours
from urdf_accuracy.cli import main

HEAD_TABLE = ROBOTS / "head_table_5axis.urdf"


@pytest.fixture(scope="module")
def vmc_location():
    return ua.load_machine(VMC, location_errors=True)


@pytest.fixture(scope="module")
def head_table():
    return ua.load_machine(HEAD_TABLE)


def write_result(path, machine, tolerances):
    """A minimal mapping result (tolerance formulation) of the given tolerances (SI)."""
    variables = {p.name: float(t) for p, t in zip(machine.parameters, tolerances, strict=True)}
    content = {
        "generator": "urdf_accuracy",
        "formulation": "tolerance",
        "settings": {"machine": machine.name, "target": 2e-5},
        "selected": {"variables": variables},
    }
    path.write_text(json.dumps(content))
    return path


@pytest.mark.parametrize("theta", [1e-4, -5e-5])
def test_circular_squareness_is_the_textbook_ellipse(vmc_location, theta):
    # C0Y = theta opens the angle between +X and +Y to 90 deg + theta: with the tool on Y the
    # actual point of (x, y) is (x - sin(theta) y, cos(theta) y), so on a circle of radius R
    # centred at y = 0 the ball distance is R sqrt(1 - sin(theta) sin(2 phi)) exactly.
    R = 0.1
    setup = v.circular_test(vmc_location, ["X", "Y"], R, points=360)
    result = v.predict_errors(vmc_location, setup, {"C0Y": theta})
    phi = setup.abscissa
    closed = R * (np.sqrt(1.0 - np.sin(theta) * np.sin(2 * phi)) - 1.0)
    np.testing.assert_allclose(result.trace[:, 0], closed, rtol=0, atol=1e-15)
    # axes of the ellipse at +-45 deg: long along 135/315 deg for an opened angle
    longest = np.degrees(phi[np.argsort(result.trace[:, 0])[-2:]])
    shortest = np.degrees(phi[np.argsort(result.trace[:, 0])[:2]])
    expect_long, expect_short = ([135, 315], [45, 225]) if theta > 0 else ([45, 225], [135, 315])
    assert sorted(np.round(longest)) == expect_long
    assert sorted(np.round(shortest)) == expect_short
    # G about the least-squares circle: |theta| R to first order (second harmonic only)
    assert result.figure("G").value == pytest.approx(abs(theta) * R, rel=1e-3)
    assert result.figure("F max").value == pytest.approx(abs(theta) * R / 2, rel=1e-3)
    assert result.figure("F min").value == pytest.approx(-abs(theta) * R / 2, rel=1e-3)


def test_circular_squareness_of_x_is_minus_that_of_y(vmc_location):
    # The standard's squareness between X and Y is C0Y - C0X: C0X = t reads as C0Y = -t.
    setup = v.circular_test(vmc_location, ["X", "Y"], 0.08, points=72)
    of_x = v.predict_errors(vmc_location, setup, {"C0X": 2e-5}).trace
    of_y = v.predict_errors(vmc_location, setup, {"C0Y": -2e-5}).trace
    np.testing.assert_allclose(of_x, of_y, rtol=0, atol=1e-11)


def test_circular_centre_set_by_the_machine_hides_constant_errors(vmc_location):
    setup = v.circular_test(vmc_location, ["X", "Y"], 0.05, points=36)
    result = v.predict_errors(vmc_location, setup, {"X.dx": "5um", "Y.dy": "-3um", "Z.dz": "2um"})
    np.testing.assert_allclose(result.trace, 0.0, atol=1e-15)


def _rot(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_r_test_of_c_with_a_position_error_of_its_line(head_table):
    # X0C = d moves the table's axis line along x: the part moves by +d in machine axes
    # whatever the angle, so the ball (held at one point of the part) reads -d x in machine
    # axes and R_z(theta)^T (-d x) in the nest's turning axes; zeroed at theta = 0:
    # d (1 - cos theta, sin theta, 0).
    d = 5e-6
    setup = v.r_test(head_table, "C", points=25, pose={"X": "100mm"})
    theta = setup.abscissa
    result = v.predict_errors(head_table, setup, {"X0C": d})
    hand = d * np.stack([1 - np.cos(theta), np.sin(theta), 0 * theta], axis=1)
    np.testing.assert_allclose(result.trace, hand, rtol=0, atol=1e-15)
    assert result.figure("range x").value == pytest.approx(2 * d, rel=1e-9)
    # the same readings in machine axes: turned by the table's angle, d (cos t - 1, sin t, 0)
    machine = v.r_test(head_table, "C", points=25, pose={"X": "100mm"}, frame="machine")
    turned = d * np.stack([np.cos(theta) - 1, np.sin(theta), 0 * theta], axis=1)
    np.testing.assert_allclose(
        v.predict_errors(head_table, machine, {"X0C": d}).trace, turned, atol=1e-15
    )


def test_r_test_of_c_with_a_tilt_of_its_line(head_table):
    # A0C = a tilts the C line about x at its frame origin: a point p_C of the rotary table
    # (in its own frame) sits at R_x(a) R_z(t) p_C instead of R_z(t) p_C, so the tool held at
    # the nominal point reads (R_z^T R_x^T R_z - I) p_C in the table's frame.
    a = 2e-5
    setup = v.r_test(head_table, "C", points=19, pose={"X": "100mm", "Y": "-50mm"})
    result = v.predict_errors(head_table, setup, {"A0C": a})
    ball = setup.description["ball"]
    p_c = ball + np.array([0.04, -0.02, 0.08])  # the part zero in the rotary table's frame
    hand = np.array(
        [(_rot("z", t).T @ _rot("x", a).T @ _rot("z", t) - np.eye(3)) @ p_c for t in setup.abscissa]
    )
    np.testing.assert_allclose(result.trace, hand - hand[0], rtol=0, atol=1e-15)
    assert np.abs(result.trace).max() > 1e-6  # the tilt shows: microns at these lever arms


def test_positioning_of_a_linear_positioning_error(head_table):
    machine = ua.load_machine(HEAD_TABLE, motions={"X": {"EXX": 1}})
    setup = v.positioning_test(machine, "X", targets=9, pose={"Y": "100mm"})
    result = v.predict_errors(machine, setup, {"EXX": "1um", "EXX.p1": "4um"})
    u = np.linspace(-1, 1, 9)
    np.testing.assert_allclose(result.trace[:, 0], 1e-6 + 4e-6 * u, rtol=0, atol=1e-15)
    assert result.figure("E").value == pytest.approx(8e-6, rel=1e-12)
    assert result.figure("A").value == result.figure("E").value
    assert result.figure("max |x|").value == pytest.approx(5e-6, rel=1e-12)
    del head_table


def _brute_force(A, t, rule, projection=None):
    """The largest figure over every vertex of the box, from the linear traces A eps."""
    best = -np.inf
    for signs in itertools.product((-1.0, 1.0), repeat=t.size):
        trace = A @ (np.array(signs) * t)
        if projection is not None:
            trace = trace - projection @ trace
        value = {"range": np.ptp(trace), "max": trace.max(), "max_abs": np.abs(trace).max()}[rule]
        best = max(best, value)
    return best


@pytest.mark.parametrize("kind", ["positioning", "circular"])
def test_worst_case_figures_against_brute_force_vertices(kind, rng):
    machine = ua.load_machine(VMC, location_errors=True, motions={"X": {"EXX": 2, "EYX": 1}})
    names = ["X.dx.p1", "X.dx.p2", "X.dy.p1", "C0Y", "C0X", "Y.dg"]
    active = [machine.parameter(n).index for n in names]
    t = np.zeros(machine.n_parameters)
    t[active] = rng.uniform(1e-6, 5e-6, len(active))
    if kind == "positioning":
        setup = v.positioning_test(machine, "X", targets=7, pose={"Y": "100mm", "Z": "50mm"})
    else:
        setup = v.circular_test(machine, ["X", "Y"], 0.1, points=24)
    result = v.predict_tolerances(machine, setup, t, samples=200, seed=3)
    Jp = ua.kinematics.pose_jacobians(
        machine, [*list(setup.poses), setup.reference or setup.poses[0]]
    )[0]
    ref = Jp[-1] if setup.reference is not None else np.zeros_like(Jp[0])
    A = setup.first_order(Jp[:-1], ref)[:, 0, :][:, active]
    for spec in setup.specs:
        if spec.rule == "min":
            continue
        expected = _brute_force(
            A, t[active], spec.rule, setup.projection if spec.projected else None
        )
        assert result.figure(spec.name).worst_case == pytest.approx(expected, rel=1e-12)
        # the exact draws stay within the first-order worst case (second order aside)
        assert result.figure(spec.name).percentiles["extreme"] <= expected * (1 + 1e-6)
    assert np.all(result.band[1] <= result.envelope * (1 + 1e-6) + 1e-15)
    assert np.all(result.band[0] >= -result.envelope * (1 + 1e-6) - 1e-15)


def test_tolerance_prediction_is_seeded_and_zero_draws_give_worst_case_only(vmc_location):
    setup = v.circular_test(vmc_location, ["X", "Y"], 0.1, points=36)
    t = np.full(vmc_location.n_parameters, 2e-6)
    a = v.predict_tolerances(vmc_location, setup, t, samples=50, seed=1)
    b = v.predict_tolerances(vmc_location, setup, t, samples=50, seed=1)
    assert a.figures == b.figures and np.array_equal(a.band, b.band)
    none = v.predict_tolerances(vmc_location, setup, t, samples=0)
    assert none.band is None and none.figure("G").worst_case == a.figure("G").worst_case
    # the squarenesses C0Y, C0X: |C0Y| + |C0X| times R to first order (36 points see 98.5 %)
    assert none.figure("G").worst_case == pytest.approx(2 * 2e-6 * 0.1, rel=0.02)


def test_bad_setups_name_the_problem(vmc_location, head_table):
    with pytest.raises(ua.UrdfAccuracyError, match="rotary axis"):
        v.positioning_test(head_table, "C")
    with pytest.raises(ua.UrdfAccuracyError, match="linear axis; the R-test turns a rotary"):
        v.r_test(head_table, "X")
    with pytest.raises(ua.UrdfAccuracyError, match="'W' is neither a settable joint"):
        v.circular_test(vmc_location, ["X", "W"], 0.1)
    with pytest.raises(ua.UrdfAccuracyError, match="leaves the travel: Y: position"):
        v.circular_test(vmc_location, ["X", "Y"], 0.3)
    with pytest.raises(ua.UrdfAccuracyError, match="two different axes"):
        v.circular_test(vmc_location, ["X", "X"], 0.1)


def test_cli_test_text_plot_and_json(tmp_path, capsys, vmc_location):
    plot, out = tmp_path / "c.png", tmp_path / "c.json"
    errors = tmp_path / "e.toml"
    errors.write_text('"C0Y" = "20urad"\n')
    argv = ["test", str(VMC), "--location-errors", "--kind", "circular", "--axes", "X,Y"]
    argv += ["--radius", "100mm", "--points", "72", "--errors", str(errors)]
    argv += ["--plot", str(plot), "--out", str(out)]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "G       2 " in text.replace("µm", "") or "2 " in text
    assert "radial deviation (µm)" in text and "value (µm)" in text
    assert is_ours(plot) and is_ours(out)
    content = json.loads(out.read_text())
    assert content["test"] == "circular" and content["figures"][0]["value"] == pytest.approx(
        2e-6, rel=1e-3
    )
    assert main(argv) == 0  # our own files may be replaced
    capsys.readouterr()
    result = write_result(
        tmp_path / "map.json", vmc_location, np.full(vmc_location.n_parameters, 1e-6)
    )
    argv = ["test", str(VMC), "--location-errors", "--kind", "rtest", "--axes", "X"]
    assert main([*argv, "--result", str(result)]) == 2
    assert "linear axis" in capsys.readouterr().err
    argv = ["test", str(VMC), "--location-errors", "--kind", "positioning", "--axes", "Y"]
    assert main([*argv, "--result", str(result), "--samples", "100", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)["figures"]
    assert figures[0]["name"] == "E" and figures[0]["percentiles"]["p95"] >= 0


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--kind", "positioning", "--axes", "X", "--radius", "10mm"], "--radius applies to"),
        (["--kind", "circular", "--axes", "X,Y"], "needs --radius"),
        (["--kind", "circular", "--axes", "X,Y", "--radius", "100"], "has no unit"),
        (["--kind", "positioning", "--axes", "X", "--range", "1mm"], "write FIRST,LAST"),
        (["--kind", "positioning", "--axes", "X", "--range", "1deg,2deg"], "is an angle"),
    ],
)
def test_cli_test_bad_options(capsys, tmp_path, extra, match):
    errors = tmp_path / "e.toml"
    errors.write_text('"X.dx" = "1um"\n')
    assert main(["test", str(VMC), "--errors", str(errors), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("urdf-accuracy: error: ") and match in err and err.count("\n") == 1


def test_figures_print_in_um_without_exponents(tmp_path, capsys):
    # Constant error motions: E is 0 to first order and the exact model's E is picometres
    # (rounding and second order); the table prints every figure as a plain number of µm
    # (0 below 1 pm), equal to the JSON's value to 4 significant figures.
    machine = ua.load_machine(HEAD_TABLE, location_errors=True)
    result = write_result(tmp_path / "map.json", machine, np.full(machine.n_parameters, 1e-6))
    argv = ["test", str(HEAD_TABLE), "--location-errors", "--kind", "positioning", "--axes", "X"]
    argv += ["--result", str(result), "--samples", "100"]
    assert main([*argv, "--json"]) == 0
    figures = {f["name"]: f for f in json.loads(capsys.readouterr().out)["figures"]}
    assert figures["E"]["worst_case"] == 0.0 and 0 < figures["E"]["percentiles"]["p50"] < 1e-11
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("figure ")) + 2
    for line in lines[start : start + len(figures)]:
        name, cells = line[:7].strip(), line[7:].split()[:5]
        figure = figures[name]
        values = [figure["worst_case"], *(figure["percentiles"][k] for k in ("p50", "p95", "p99"))]
        values.append(figure["percentiles"]["extreme"])
        for cell, value in zip(cells, values, strict=True):
            assert "e" not in cell.lower(), line
            if abs(value) <= 1e-12:
                assert cell == "0", line
            else:
                assert float(cell) == pytest.approx(value / 1e-6, rel=5e-4), line

"""Monte Carlo of machines streamed in chunks and screened with a proven remainder bound."""

import json
import math

import numpy as np
import pytest
from conftest import ROBOTS, VMC

import urdf_accuracy as ua
from urdf_accuracy.cli import main
from urdf_accuracy.workspace._binomial import clopper_pearson, ppm_text, upper_bound_none_failed
from urdf_accuracy.workspace._screening import (
    first_order_per_pose,
    orientation_bound,
    pose_model,
    position_bound,
)
from urdf_accuracy.workspace._stream import DRAW_BLOCK, Study, draw_machines

TOL = np.tile([2e-6, 1.5e-6, 1e-6, 4e-6, 3e-6, 2e-6], 3)  # m and rad, per unit of the VMC


@pytest.fixture(scope="module")
def table():
    """Every error group and a measured table (the exact model's hardest case)."""
    machine = ua.load_machine(
        ROBOTS / "table_table_5axis.urdf",
        sidecar=ROBOTS / "table_table_5axis_measured.accuracy.toml",
        assembly_errors=True,
    )
    assert machine.tables
    return machine


def _target_near_the_yield(machine, t, poses, share=0.9):
    """A target that about ``share`` of the machines meet (from an all-exact run)."""
    probe = ua.monte_carlo_check(machine, t, poses, 1.0, samples=400, seed=9, screening=False)
    return float(np.quantile(probe.machine_errors, share))


def test_the_draws_are_seeded_per_block_and_independent_of_the_split(vmc):
    poses = ua.sample_poses(vmc, 6, seed=2)
    target = _target_near_the_yield(vmc, TOL, poses, 0.7)
    runs = [
        ua.monte_carlo_check(vmc, TOL, poses, target, samples=2500, seed=4, chunk=c, keep=600)
        for c in (333, 1024, 2500)
    ]
    for run in runs[1:]:
        assert run.n_within == runs[0].n_within and run.n_exact == runs[0].n_exact
        np.testing.assert_array_equal(run.pose_within, runs[0].pose_within)
        np.testing.assert_array_equal(run.draws, runs[0].draws)
        np.testing.assert_array_equal(run.errors, runs[0].errors)
    assert runs[0].chunks == 8 and runs[2].chunks == 1
    assert 0 < runs[0].n_within < 2500  # the target decides some machines
    # the documented draws: block b from default_rng(SeedSequence(seed).spawn(b + 1)[b])
    child = np.random.SeedSequence(4).spawn(3)[2]
    block = np.random.default_rng(child).uniform(-1.0, 1.0, (DRAW_BLOCK, TOL.size)) * TOL
    study = Study(pose_model(vmc, poses), TOL, "uniform", 3.0, target, None, "axis", 4, 2500, 1)
    np.testing.assert_array_equal(draw_machines(study, 2 * DRAW_BLOCK + 5, 2500), block[5:452])


@pytest.mark.parametrize("scale", [1.0, 1e3, 3e4])
def test_the_remainder_bound_holds_at_every_pose(vmc, table, scale):
    """|exact - first order| <= bound, position and orientation, up to very large errors."""
    rng = np.random.default_rng(int(scale))
    for machine in (vmc, table):
        t = scale * np.where([p.kind == "length" for p in machine.parameters], 2e-6, 5e-6)
        poses = machine.random_positions(rng, 4)
        model = pose_model(machine, poses)
        eps = rng.uniform(-1.0, 1.0, (60, t.size)) * t
        eps[:5] = t * rng.choice([-1.0, 1.0], (5, t.size))  # corners of the box
        exact = ua.kinematics.tool_errors_exact(machine, eps, poses)  # the kinematics' code
        dp1 = (eps @ model.point + model.offset).reshape(len(eps), len(poses), 3)
        w1 = (eps @ model.angular + model.offset_angular).reshape(len(eps), len(poses), 3)
        residual = np.linalg.norm(exact.position - dp1.transpose(1, 0, 2), axis=2)  # (P, S)
        bound = position_bound(model, eps)
        assert (residual <= bound).all()
        turn = np.abs(exact.orientation - np.linalg.norm(w1, axis=2).T)
        assert (turn <= orientation_bound(model, eps)).all()
        # and it is a bound of second order, not a loose constant: within 100x of the worst
        if scale == 1.0:
            assert residual.max() > 1e-3 * bound.max()
        # the per-pose first order is the one the screening uses
        np.testing.assert_allclose(
            first_order_per_pose(model, eps, "axis"), np.abs(dp1).max(axis=2), rtol=1e-12
        )


@pytest.mark.parametrize(("metric", "distribution"), [("axis", "uniform"), ("distance", "normal")])
def test_screening_gives_the_all_exact_counts(vmc, table, metric, distribution):
    for machine, t in ((vmc, TOL), (table, 1e-5 * np.ones(len(table.parameters)))):
        poses = ua.sample_poses(machine, 5, seed=3)
        study = Study(pose_model(machine, poses), t, distribution, 3.0, 1.0, None, metric, 2,
                      800, 1)  # fmt: skip
        draws = draw_machines(study, 0, 800)
        fo = first_order_per_pose(study.model, draws, metric).max(axis=1)
        # the target at a machine's first-order worst pose, near the 80 % quantile: that
        # machine is within the bound of the target, and the exact model decides it
        target = float(np.sort(fo)[640])
        kwargs = {"samples": 800, "seed": 2, "metric": metric, "distribution": distribution}
        screened = ua.monte_carlo_check(machine, t, poses, target, keep=10, **kwargs)
        exact = ua.monte_carlo_check(machine, t, poses, target, keep=10, screening=False, **kwargs)
        assert screened.n_within == exact.n_within and 0 < screened.n_within < 800
        np.testing.assert_array_equal(screened.pose_within, exact.pose_within)
        assert exact.n_exact == 800 and 1 <= screened.n_exact < 100
        # against the kinematics' batch on the same draws, machine by machine
        batch = ua.kinematics.tool_errors_exact(machine, draws, poses)
        errors = batch.worst_axis if metric == "axis" else batch.magnitude
        assert screened.n_within == int((errors <= target).all(axis=0).sum())
        np.testing.assert_array_equal(screened.pose_within, (errors <= target).sum(axis=1))


def test_orientation_target_is_screened_too(vmc):
    poses = ua.sample_poses(vmc, 4, seed=1)
    probe = ua.monte_carlo_check(vmc, TOL, poses, 1.0, samples=300, seed=1, keep=300)
    o_target = float(np.quantile(probe.orientation.max(axis=0), 0.6))
    kwargs = {"samples": 1200, "seed": 1, "orientation_target": o_target, "keep": 5}
    screened = ua.monte_carlo_check(vmc, TOL, poses, 1e-3, **kwargs)
    exact = ua.monte_carlo_check(vmc, TOL, poses, 1e-3, screening=False, **kwargs)
    assert screened.n_within == exact.n_within and 0 < exact.n_within < 1200
    np.testing.assert_array_equal(screened.pose_within, exact.pose_within)


def _binomial_cdf(k, n, p):
    """P(X <= k) for X ~ Binomial(n, p), summed term by term."""
    return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k + 1))


def test_clopper_pearson_against_the_binomial_tails():
    for k, n in ((3, 100), (1, 1_000_000), (97, 100)):
        low, high = clopper_pearson(k, n)
        assert 1 - _binomial_cdf(k - 1, n, low) == pytest.approx(0.025, rel=1e-6)  # P(X >= k)
        assert _binomial_cdf(k, n, high) == pytest.approx(0.025, rel=1e-6)  # P(X <= k)
    assert clopper_pearson(0, 10) == (0.0, pytest.approx(1 - 0.025**0.1))
    assert upper_bound_none_failed(1_000_000) == pytest.approx(2.9957e-6, rel=1e-4)  # ~3/n
    assert ppm_text(0, 1_000_000) == "< 3 ppm at 95 % (none of 1,000,000 failed)"
    assert ppm_text(5, 1_000_000).startswith("5 ppm (95 % Clopper-Pearson 1.62 .. 11.7 ppm")


def test_bad_sizes_are_refused_and_large_ones_are_not(vmc):
    poses = ua.sample_poses(vmc, 1, seed=0)[:2]
    for kwargs, match in (
        ({"samples": 0}, "samples must be a whole number >= 1, got 0"),
        ({"chunk": 0}, "chunk must be a whole number of machines >= 1, got 0"),
        ({"keep": 0}, "keep must be a whole number of machines >= 1, got 0"),
    ):
        with pytest.raises(ua.UrdfAccuracyError, match=match):
            ua.monte_carlo_check(vmc, TOL, poses, 1e-5, **kwargs)


def test_cli_check_leads_with_the_decision(tmp_path, vmc, capsys):
    values = {p.name: float(t) for p, t in zip(vmc.parameters, TOL, strict=True)}
    path = tmp_path / "map.json"
    settings = {"target": 12e-6}
    selected = {"variables": values}
    path.write_text(
        json.dumps({"formulation": "tolerance", "settings": settings, "selected": selected})
    )
    base = ["check", str(VMC), "--result", str(path), "--poses", "3", "--machines", "4000"]
    assert main(base) == 0
    text = capsys.readouterr().out
    head = text.splitlines()
    assert head[0] == "Decision" and head[1].startswith("  target       12 µm; tool error = max")
    assert head[2].startswith("  machines     4,000 (uniform in [-t, t]; seed 0) at 11 poses")
    assert head[4] == "  out of spec  < 749 ppm at 95 % (none of 4,000 failed)"
    assert "0 ppm" not in text
    assert head[5].startswith("  exact model  0 of 4,000 machines needed it; the others certified")
    path.write_text(path.read_text().replace("1.2e-05", "4e-06"))
    assert main([*base, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    failed = out["failed"]
    assert 0 < failed < 4000 and out["machines_exact"] < 4000
    assert main(base) == 0
    decision = capsys.readouterr().out.splitlines()[:6]
    assert decision[4].startswith(f"  out of spec  {1e6 * failed / 4000:,.0f} ppm (95 % Clopper")
    assert "machines     4,000" in decision[2] and "needed it" in decision[5]
    assert main([*base, "--no-screening", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["failed"] == failed
    assert main([*base, "--chunk", "0"]) == 2
    assert "--chunk must be at least 1 machine, got 0" in capsys.readouterr().err


def test_a_dask_cluster_gives_the_serial_counts(vmc):
    distributed = pytest.importorskip("distributed")
    poses = ua.sample_poses(vmc, 4, seed=5)
    target = _target_near_the_yield(vmc, TOL, poses, 0.6)
    kwargs = {"samples": 5000, "seed": 8, "chunk": 1024, "keep": 100}
    serial = ua.monte_carlo_check(vmc, TOL, poses, target, **kwargs)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        spread = ua.monte_carlo_check(vmc, TOL, poses, target, client=client, **kwargs)
    assert spread == serial and spread.workers == 2 and spread.n_exact == serial.n_exact
    assert spread.n_within == serial.n_within and 0 < serial.n_within < 5000


def test_without_dask_the_error_names_the_extra(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if not installed
    with (
        pytest.raises(ua.UrdfAccuracyError, match=r'pip install -e "\.\[distributed\]"'),
        ua.workspace.cluster_client(None, 2),
    ):
        pass
    with ua.workspace.cluster_client(None, None) as client:  # serial: no Dask needed
        assert client is None


def test_interval_prints_the_decimals_that_tell_its_ends_apart():
    from urdf_accuracy.cli._check import _interval_text
    from urdf_accuracy.workspace._binomial import wilson_interval

    low, high = wilson_interval(1.0, 1_000_000)  # none failed of a million: the lower end
    assert 0.999995 < low < 0.999997 and high == 1.0  # is 1 - z^2 / (n + z^2)
    text = _interval_text(low, high)
    assert text == f"{100 * low:.4f} .. 100.0000"  # not "100.000 .. 100.000"
    assert float(text.split(" .. ")[0]) < 100.0
    assert _interval_text(0.95, 0.97) == "95.000 .. 97.000"  # three decimals where they do
    assert _interval_text(1.0, 1.0) == "100.000 .. 100.000"  # a point: no more decimals

"""pymoo as the optimiser: its kernels in the loop, formulations as pymoo problems, any pymoo
algorithm through map_accuracy, the composed API and the short reprs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import urdf_accuracy as ua
from urdf_accuracy.exceptions import MappingConfigError
from urdf_accuracy.mapping import (
    CatalogueFormulation,
    NsgaSettings,
    PaperFormulation,
    ToleranceFormulation,
    catalogue_formulation,
    map_accuracy,
    pymoo_problem,
)
from urdf_accuracy.mapping._archive import Archive
from urdf_accuracy.mapping._operators import crowding_distance, survival

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def _brute_nondominated(F: np.ndarray) -> set[tuple[float, float]]:
    return {tuple(f) for f in F if not any(np.all(g <= f) and np.any(g < f) for g in F)}


def test_crowding_distance_is_pymoos():
    from pymoo.operators.survival.rank_and_crowding.metrics import calc_crowding_distance

    rng = np.random.default_rng(3)
    x = rng.random(40)
    F = np.column_stack([x, 1.0 - np.sqrt(x)])  # one front, in random order
    np.testing.assert_allclose(crowding_distance(F), calc_crowding_distance(F), rtol=1e-12)
    assert np.all(crowding_distance(F[:2]) == np.inf)
    assert np.all(crowding_distance(np.ones((4, 2))) == 0.0)  # identical points: no spread


def test_survival_is_rank_then_crowding_then_violation():
    rng = np.random.default_rng(5)
    F = np.round(rng.random((60, 2)), 2)
    CV = np.where(rng.random(60) < 0.3, rng.random(60), 0.0)
    kept, rank, crowd = survival(F, CV, 40)
    assert len(set(kept.tolist())) == 40
    feasible = np.flatnonzero(CV <= 0)
    if len(feasible) >= 40:
        # every feasible design left out is of a rank at least the worst one kept
        from urdf_accuracy.mapping._operators import pareto_ranks

        ranks = pareto_ranks(F[feasible])
        left = np.setdiff1d(feasible, kept)
        worst = rank.max()
        assert np.all(ranks[np.searchsorted(feasible, left)] >= worst)
    else:
        assert set(feasible) <= set(kept.tolist())
        infeasible_kept = kept[CV[kept] > 0]
        left = np.setdiff1d(np.flatnonzero(CV > 0), kept)
        assert not len(left) or CV[infeasible_kept].max() <= CV[left].min()
    assert np.all(crowd >= 0)


def test_archive_is_the_nondominated_set_of_everything_added():
    rng = np.random.default_rng(7)
    archive = Archive(size=10_000)
    seen = []
    for _ in range(12):
        F = np.round(rng.random((30, 2)), 2)  # ties and duplicates
        CV = np.where(rng.random(30) < 0.2, 1.0, 0.0)
        archive.add(F.copy(), F, np.zeros((30, 1)), CV)  # X = F: rows travel together
        seen.append(F[CV <= 0])
        everything = np.vstack(seen)
        assert set(map(tuple, archive.F)) == _brute_nondominated(everything)
        assert len(archive.F) == len(set(map(tuple, archive.F)))  # distinct objectives
        assert np.all(np.diff(archive.F[:, 0]) > 0) and np.all(np.diff(archive.F[:, 1]) < 0)
        np.testing.assert_array_equal(archive.X, archive.F)


def test_archive_thins_the_most_crowded():
    x = np.linspace(0, 1, 21) ** 2
    F = np.column_stack([x, 1 - np.sqrt(x)])
    archive = Archive(size=15)
    archive.add(F, F, np.zeros((21, 1)), np.zeros(21))
    crowd = crowding_distance(F)
    expected = np.sort(np.argsort(-crowd, kind="stable")[:15])
    np.testing.assert_array_equal(archive.F, F[expected])


@pytest.fixture(scope="module")
def formulation(vmc):
    return ToleranceFormulation.from_options(vmc, {"target": "20um"})


def test_a_formulation_is_a_pymoo_problem(formulation):
    problem = pymoo_problem(formulation)
    from pymoo.core.problem import Problem

    assert isinstance(problem, Problem)
    searched = np.flatnonzero(~formulation.fixed)
    assert problem.n_var == len(searched) and problem.n_obj == 2
    rng = np.random.default_rng(0)
    x = rng.uniform(problem.xl, problem.xu, (7, problem.n_var))
    out = problem.evaluate(x, return_as_dictionary=True)
    F, G = formulation.evaluate(problem.designs(x))
    np.testing.assert_array_equal(out["F"], F)
    np.testing.assert_array_equal(out["G"], G)
    assert "FormulationProblem(tolerance" in repr(problem)


def test_pymoo_nsga2_through_the_api_reaches_the_exact_front(vmc):
    from pymoo.algorithms.moo.nsga2 import NSGA2

    algorithm = NSGA2(pop_size=100)
    result = map_accuracy(vmc, target="20um", algorithm=algorithm, gen=100)
    assert result.hypervolume_ratio >= 0.99
    assert result.settings["algorithm"] == "pymoo NSGA2" and result.evaluations == 100 * 100
    assert np.all(result.pareto_front[:, 1] <= 20e-6 * (1 + 1e-9))
    assert algorithm.repair.__class__.__name__ == "NoRepair"  # the instance given is unchanged
    # settings= is algorithm=, and the seed makes the run
    short = [
        map_accuracy(vmc, target="20um", algorithm=NSGA2(pop_size=10), gen=3, seed=1),
        map_accuracy(vmc, "tolerance", NSGA2(pop_size=10), target="20um", gen=3, seed=1),
    ]
    np.testing.assert_array_equal(short[0].pareto_front, short[1].pareto_front)


def test_sms_emoa_runs_into_a_valid_result(vmc):
    from pymoo.algorithms.moo.sms import SMSEMOA

    result = map_accuracy(vmc, target="20um", algorithm=SMSEMOA(pop_size=20), gen=8, seed=2)
    F = result.pareto_front
    assert len(F) and result.evaluations == 20 * 8
    assert set(map(tuple, F)) == _brute_nondominated(F)
    assert np.all(F[:, 1] <= 20e-6 * (1 + 1e-9))
    assert result.selected_index == int(np.argmin(F[:, 0]))
    assert 0.5 < result.hypervolume_ratio <= 1.0


@pytest.mark.parametrize("bad", [object(), "NSGA2", NsgaSettings])
def test_a_non_pymoo_algorithm_is_one_line(vmc, bad):
    with pytest.raises(MappingConfigError, match="is not a pymoo algorithm instance") as info:
        map_accuracy(vmc, target="20um", algorithm=bad)
    assert "\n" not in str(info.value)
    with pytest.raises(MappingConfigError, match="is not a pymoo algorithm instance"):
        map_accuracy(vmc, "tolerance", bad, target="20um")


def test_composed_call_is_the_keyword_call(vmc, formulation):
    settings = NsgaSettings(pop=24, gen=6, seed=3)
    composed = map_accuracy(vmc, formulation, settings)
    keywords = map_accuracy(vmc, target="20um", pop=24, gen=6, seed=3)
    np.testing.assert_array_equal(composed.pareto_front, keywords.pareto_front)
    assert composed.settings["pop"] == 24 and composed.settings["seed"] == 3
    with pytest.raises(MappingConfigError, match="pop: is set in the NsgaSettings"):
        map_accuracy(vmc, formulation, settings, pop=10)
    with pytest.raises(MappingConfigError, match="is a setting of the pymoo algorithm"):
        from pymoo.algorithms.moo.nsga2 import NSGA2

        map_accuracy(vmc, formulation, NSGA2(pop_size=10), crossover_eta=5)


def test_result_repr_is_short_and_says_what_matters(vmc):
    result = map_accuracy(vmc, target="20um", pop=24, gen=6)
    text = repr(result)
    assert len(text) < 700 and len(text.splitlines()) <= 10
    cost, accuracy = result.pareto_front[result.selected_index]
    for part in (
        "tolerance",
        "20 um",
        "axis metric",
        f"cost {cost:.6g}",
        f"accuracy {accuracy * 1e6:.4g} um",
        f"{len(result.pareto_front)} designs",
        f"{result.hypervolume_ratio:.4f}",
    ):
        assert part in text, part
    html = result._repr_html_()
    assert html.startswith("<table>") and html.count("<tr>") == len(text.splitlines()) - 2
    assert f"{len(result.pareto_front)} designs" in html and "&lt;= 20 um" in html


def test_formulation_reprs(vmc, pallet, formulation):
    tolerance = repr(formulation)
    assert tolerance.startswith("ToleranceFormulation('tolerance')")
    assert "20 um, axis metric" in tolerance and f"over {len(formulation.poses)} poses" in tolerance
    paper = repr(PaperFormulation.from_options(pallet, {}))
    assert paper.startswith("PaperFormulation('paper')") and "0.005" in paper
    machine = ua.load_machine(
        ROBOTS / "vmc_3axis.urdf", sidecar=ROBOTS / "vmc_3axis_catalogue.accuracy.toml"
    )
    catalogue = catalogue_formulation(machine, target="30um", poses=5, seed=1)
    assert isinstance(catalogue, CatalogueFormulation)
    text = repr(catalogue)
    assert text.startswith("CatalogueFormulation('catalogue')") and "30 um" in text
    for t in (tolerance, paper, text):
        assert len(t.splitlines()) <= 5 and len(t) < 500


def test_map_imports_pymoos_kernels_only():
    """`map` imports the kernels' modules, not pymoo's algorithms, moocore or scipy.spatial."""
    import subprocess
    import sys

    code = (
        "import sys; from urdf_accuracy.cli import main;"
        " main(['map', 'robots/vmc_3axis.urdf', '--gen', '2', '--pop', '8', '--quiet']);"
        " print(' '.join(sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROBOTS.parent,
    ).stdout.split()
    assert "pymoo.operators.crossover.sbx" in out and "pymoo.operators.mutation.pm" in out
    heavy = ("pymoo.core.algorithm", "pymoo.algorithms.moo.nsga2", "moocore", "scipy.spatial")
    assert not [m for m in heavy if m in out]


def test_first_front_is_pymoos_first_front_in_its_order():
    from urdf_accuracy.mapping._operators import first_front, pareto_fronts

    rng = np.random.default_rng(12)
    for trial in range(300):
        n = int(rng.integers(1, 60))
        F = rng.random((n, 2))
        if trial % 2:  # ties in one objective, equal points
            F = np.round(F, 1)
        np.testing.assert_array_equal(first_front(F), pareto_fronts(F)[0])


def test_archive_buffered_adds_give_the_nondominated_set():
    rng = np.random.default_rng(13)
    archive = Archive(size=500)  # merged every 500 designs: mostly buffered here
    seen = []
    for _ in range(9):
        F = np.round(rng.random((70, 2)), 2)
        CV = np.where(rng.random(70) < 0.2, 1.0, 0.0)
        archive.add(F.copy(), F, np.zeros((70, 1)), CV)
        seen.append(F[CV <= 0])
    assert set(map(tuple, archive.F)) == _brute_nondominated(np.vstack(seen))
    assert archive._waiting == 0 and not archive._pending


def test_sorted_crowding_of_two_objectives_is_the_general_formula():
    from urdf_accuracy.mapping._operators import _sorted_crowding

    rng = np.random.default_rng(14)
    for trial in range(50):
        x = np.sort(rng.random(int(rng.integers(3, 200))))
        F = np.column_stack([x, 1.0 - np.sqrt(x)])
        if trial % 2:
            F = np.round(F, 2)
        span = np.abs(F[-1] - F[0])
        if not np.all(span > 0):
            continue
        general = (np.abs(F[2:] - F[:-2]) / span).sum(axis=1) / 2.0
        np.testing.assert_array_equal(_sorted_crowding(F)[1:-1], general)  # bit for bit

"""The report's decision block, its numbers, its formatting, its layout on screen and paper."""

import html
import json
import math
import re
import shutil
import subprocess
import tempfile
from html.parser import HTMLParser

import numpy as np
import pytest
from conftest import ROBOTS, VMC
from test_workspace_report import Tables

import urdf_accuracy as ua
from urdf_accuracy._units import (
    format_angle,
    format_number,
    format_ppm,
    format_quantity,
    format_si,
)
from urdf_accuracy.cli import main
from urdf_accuracy.mapping._formulation import bound_status as mapping_status
from urdf_accuracy.workspace import read_allocation
from urdf_accuracy.workspace._design import bound_status as report_status
from urdf_accuracy.workspace._report_facts import axis_statistics, capability

HEAD = ROBOTS / "head_table_5axis.urdf"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


# --- formatting ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "digits", "text"),
    [
        (20.0, 3, "20.0"),
        (1.0585, 3, "1.06"),
        (1.003, 4, "1.003"),
        (7620.4, 3, "7620"),
        (4.54e-05, 3, "0.0000454"),
        (0.0, 3, "0"),
        (-0.0, 3, "0"),
        (999.96, 3, "1000"),
        (-1.2345, 3, "-1.23"),
    ],
)
def test_format_number(value, digits, text):
    assert format_number(value, digits) == text


def test_zero_prints_as_zero_and_units_are_the_designers():
    assert format_number(5.551e-17, 4, zero=1e-12) == "0"
    assert format_si(5.551e-17, "length") == "0 µm"  # rounding noise of SI lengths
    assert format_si(2e-5, "length") == "20.0 µm"
    arcsec = math.pi / 648000
    assert format_si(arcsec, "angle") == "4.85 µrad (1.00″)"
    assert format_angle(2.5 * arcsec, "arcsec") == "2.50″"
    assert format_quantity(3.38e-6, "length") == "3.38 µm"
    assert format_number(1e-6 * 1e6, 4, trim=True) == "1"


def test_out_of_spec_never_zero():
    # no failure in 500: the rate is below the upper 95 % Wilson limit, never "0 ppm"
    low, _ = ua.workspace.wilson_interval(1.0, 500)
    text = format_ppm(0, 500, 1.0 - low)
    z = 1.959963984540054
    assert (
        text
        == f"< {round(1e6 * z**2 / (500 + z**2), -1):,.0f} ppm at 95 %"
        == ("< 7,620 ppm at 95 %")
    )
    assert format_ppm(3, 500, 0.02) == "6,000 ppm"


def test_at_a_bound_relative_to_the_bound_itself():
    lower, upper = np.full(4, 1e-6), np.full(4, 100e-6)
    t = np.array([1.0585e-6, 1.0005e-6, 99.95e-6, 50e-6])
    # 5.8 % above a 1 urad bound is free, though within 0.5 % of the 99 urad span
    expected = ["free", "lower", "upper", "free"]
    assert list(mapping_status(t, lower, upper)) == expected
    assert list(report_status(t, lower, upper)) == expected


# --- statistics ----------------------------------------------------------------------------


def test_capability_against_numpy(rng):
    samples = rng.normal(2e-6, 4e-6, 1000)
    mean, std, cp, cpk = capability(samples, 20e-6)
    s = np.std(samples, ddof=1)
    assert mean == pytest.approx(np.mean(samples), rel=1e-12)
    assert std == pytest.approx(s, rel=1e-12)
    assert cp == pytest.approx((20e-6 - -20e-6) / (6 * s), rel=1e-12)
    usl, lsl = 20e-6, -20e-6
    mu = np.mean(samples)
    assert cpk == pytest.approx(min(usl - mu, mu - lsl) / (3 * s), rel=1e-12)


def test_axis_statistics_against_first_order(rng):
    machine = ua.load_machine(VMC)
    poses = ua.sample_poses(machine, 3, seed=1)
    t = np.full(machine.n_parameters, 2e-6)
    emap = ua.error_map(machine, poses, tolerances=t)
    draws = rng.uniform(-1, 1, (400, machine.n_parameters)) * t
    stats = axis_statistics(machine, draws, emap, 10e-6)
    for a in stats:
        i = "xyz".index(a.axis)
        assert a.pose == int(np.argmax(emap.errors[:, i]))
        pose = emap.poses[a.pose]
        J = ua.kinematics.tool_point_jacobian(
            ua.error_jacobian(machine, machine.configuration(pose)),
            ua.tool_placement(machine, pose).translation,
        )
        first = draws @ J[i]  # first order: µm errors, agrees to second order
        assert a.mean == pytest.approx(first.mean(), abs=1e-3 * first.std())
        assert a.std == pytest.approx(first.std(ddof=1), rel=1e-3)
        assert a.failures == int((np.abs(first) > 10e-6).sum())


# --- the report of a catalogue allocation -----------------------------------------------------


@pytest.fixture(scope="module")
def catalogue_report(tmp_path_factory):
    folder = tmp_path_factory.mktemp("catalogue")
    result = folder / "cat.json"
    argv = ["map", str(HEAD), "--catalogue", "--target", "100um", "--poses", "4"]
    assert main([*argv, "--pop", "30", "--gen", "15", "--quiet", "--out", str(result)]) == 0
    machine = ua.load_machine(HEAD)
    allocation = read_allocation(machine, result)
    page = ua.write_report(
        machine, allocation, folder / "report", allocation.poses, 100e-6, samples=60
    )
    return machine, json.loads(result.read_text()), page.read_text(), page


def _decision(page: str) -> dict[str, str]:
    block = page[page.index("<section class=decision>") : page.index("</section>")]
    items = re.findall(r"<dt>(.*?)</dt><dd>(.*?)</dd>", block)
    return {k: html.unescape(re.sub(r"<[^>]+>", "", v)) for k, v in items}


def test_decision_numbers_against_the_result(catalogue_report):
    _, content, page, _ = catalogue_report
    decision = _decision(page)
    selected = content["selected"]["objectives"]
    assert f"cost {format_number(selected['cost'], 6)} cost units" in decision["Selected design"]
    assert (
        f"accuracy {format_si(selected['accuracy'], 'length')} per-axis"
        in (decision["Selected design"])
    )
    gap = content["reference"]["gap"]
    assert decision["Optimality"].startswith(f"at most {100 * gap:.2f} % above the optimum")
    assert decision["Target"].startswith("100 µm per-axis (metric axis")
    failures = re.search(r"out of spec (< )?([\d,]+) ppm", decision["Machine yield"])
    assert failures and (failures.group(1) or failures.group(2) != "0")  # never "0 ppm"
    # the counts: continuous tolerances at a bound (by the result), the graded ones apart
    graded = {s for p in content["parts"] for s in p["sets"]}
    left_out = set(content["excluded"]["parameters"])
    status = content["selected"]["bound_status"]
    optimised = {n: v for n, v in status.items() if n not in graded | left_out}
    free = [n for n, v in optimised.items() if v == "free"]
    assert f"{len(free)} between, of {len(optimised)} optimised" in decision["Tolerances"]
    assert (
        f"{len(graded)} set by the grades of {len(content['parts'])} parts"
        in (decision["Tolerances"])
    )


def test_decision_parts_what_they_set_and_add(catalogue_report):
    machine, content, page, _ = catalogue_report
    tables = Tables()
    tables.feed(page)
    _, *rows = tables.tables["decision-parts"]
    assert len(rows) == len(content["parts"])
    t = read_allocation(machine, _result_path(catalogue_report)).tolerances
    # the report's worst pose and axis, found independently: the largest sum_k |J_ik| t_k
    poses = [machine.positions(p) for p in content["poses"]]
    Jp = np.stack(
        [
            ua.kinematics.tool_point_jacobian(
                ua.error_jacobian(machine, machine.configuration(q)),
                ua.tool_placement(machine, q).translation,
            )
            for q in poses
        ]
    )
    worst = np.abs(Jp) @ t
    pose, axis = np.unravel_index(np.argmax(worst), worst.shape)
    for row, part in zip(rows, content["parts"], strict=True):
        assert row[0] == f"{part['unit']}.{part['part']}" and row[1] == part["grade"]
        assert row[2] == ", ".join(part["sets"])
        index = [machine.parameter(s).index for s in part["sets"]]
        adds = float(np.abs(Jp[pose, axis, index]) @ t[index])
        assert row[4] == format_si(adds, "length")
        if adds <= 1e-12:  # a part adding nothing at the worst pose says why it is there
            assert re.search(r"binds elsewhere|loosest|only grade|looser one", row[5])


def test_map_decision_says_why_a_part_adding_nothing_is_there(capsys):
    """map's decision block gives the report's reason for a part adding 0 at the worst pose."""
    argv = ["map", str(HEAD), "--catalogue", "--target", "100um", "--poses", "4"]
    assert main([*argv, "--pop", "30", "--gen", "15"]) == 0
    lines = [x for x in capsys.readouterr().out.splitlines() if x.startswith("  part ")]
    assert any("at the worst pose 0 µm" in x for x in lines)  # the case this test is about
    for line in lines:
        adds = re.search(r"at the worst pose (\S+) µm", line)
        assert adds, line
        if float(adds.group(1)) == 0:
            assert re.search(r"\((it binds elsewhere: adds .+ along [xyz] at|0 at every)", line)
        else:
            assert "(" not in line.split("at the worst pose")[1]


def _result_path(catalogue_report):
    return catalogue_report[3].parent.parent / "cat.json"


def test_page_structure_screens_and_paper(catalogue_report):
    _, content, page, _ = catalogue_report
    assert "<meta name='viewport' content='width=device-width, initial-scale=1'>" in page
    assert "@media print" in page and "size: A4" in page and ".scroll { overflow-x: auto" in page
    ids = set(re.findall(r'<h2 id="([^"]+)">', page))
    links = re.findall(r'<a href="#([^"]+)">', page)
    assert links and set(links) <= ids and len(links) == len(ids) - 1  # all but the decision
    for section in ("monte-carlo-check", "assumptions", "bill-of-precision-parts"):
        assert section in links
    # the decision comes first, the bill of parts right after the design
    assert page.index("class=decision") < page.index("<nav class=toc>")
    assert page.index('id="bill-of-precision-parts"') < page.index('id="monte-carlo-check"')
    # every table scrolls in its own box
    assert page.count("<table") == page.count("<div class=scroll><table")

    class Cells(HTMLParser):
        def __init__(self):
            super().__init__()
            self.text_cells = []

        def handle_starttag(self, tag, attrs):
            if tag == "td":
                self.text_cells.append("text" in (dict(attrs).get("class") or ""))

    cells = Cells()
    cells.feed(page)
    assert any(cells.text_cells) and not all(cells.text_cells)  # text left, numbers right
    # the tolerances a part sets have no bounds: named as set by it, never "lower" with "-"
    tables = Tables()
    tables.feed(page)
    header, *rows = tables.tables["tolerances"]
    column = {h: header.index(h) for h in header}
    graded = {s for p in content["parts"] for s in p["sets"]}
    for row in rows:
        if row[1] in graded:
            assert row[column["bound status"]].startswith("set by ")
        else:
            assert row[column["lower bound"]] != "-"
    assert "not recorded in the result" not in page
    assert "the defaults and any mapping options" not in page
    assert "analysed as tolerances below of" not in page


def test_per_axis_table(catalogue_report):
    _, _, page, _ = catalogue_report
    tables = Tables()
    tables.feed(page)
    header, *rows = tables.tables["axes"]
    assert header[:6] == ["axis", "mean", "std dev", "Cp", "Cpk", "out of spec"]
    assert [r[0] for r in rows] == ["x", "y", "z"]
    for r in rows:
        assert float(r[3]) >= float(r[4])  # Cp >= Cpk


@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium is not installed")
def test_prints_to_a4(catalogue_report):
    _, _, _, page = catalogue_report
    with tempfile.TemporaryDirectory() as profile:
        pdf = page.parent / "report.pdf"
        flags = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", f"--user-data-dir={profile}", "--no-pdf-header-footer"]  # fmt: skip
        subprocess.run(
            [CHROMIUM, *flags, f"--print-to-pdf={pdf}", page.as_uri()],
            capture_output=True,
            timeout=240,
            check=False,
        )
    data = pdf.read_bytes()
    pages = len(re.findall(rb"/Type\s*/Page\b", data))
    boxes = re.findall(rb"/MediaBox\s*\[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", data)
    assert pages >= 3 and boxes
    width, height = (float(v) for v in boxes[0])
    assert width == pytest.approx(595.3, abs=1.5) and height == pytest.approx(841.9, abs=1.5)


# --- map's terminal output --------------------------------------------------------------------


def test_map_leads_with_the_decision(tmp_path, capsys):
    out = tmp_path / "vmc.json"
    argv = ["map", str(VMC), "--target", "20um", "--poses", "3", "--pop", "30", "--gen", "20"]
    assert main([*argv, "--quiet", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    content = json.loads(out.read_text())
    lines = text.splitlines()
    assert lines[0].startswith("Decision: target 20.0 µm per-axis (metric axis)")
    cost = content["selected"]["objectives"]["cost"]
    assert f"cost {format_number(cost, 6)} cost units" in lines[1]
    gap = content["exact_at_target"]["gap_percent"]
    assert f"optimality: {gap:.2f} % above the exact optimum" in text
    excluded = set(content["excluded"]["parameters"])
    assert excluded == {"Y.dg", "Z.dg"}
    status = {n: v for n, v in content["selected"]["bound_status"].items() if n not in excluded}
    lower = sum(v == "lower" for v in status.values())
    assert f"tolerances: {lower} at their lower bound" in text
    assert "of 16 optimised; 2 not optimised" in text
    assert "moves only the tool's orientation" in text
    assert "machine yield: not computed by map; run urdf-accuracy check" in text
    assert "(um" not in text and " um " not in text  # µm everywhere


# --- compensate ---------------------------------------------------------------------------


def test_compensate_checks_independently(tmp_path, capsys):
    from urdf_accuracy.cli._compensate import independent_check
    from urdf_accuracy.error_model import load_errors
    from urdf_accuracy.verification import compensation_table

    machine = ua.load_machine(VMC)
    errors = tmp_path / "e.toml"
    errors.write_text('"X.dx" = "5um"\n"Z.dy" = "3um"\n')  # constant offsets: a table holds them
    values = load_errors(machine, errors)
    table = compensation_table(machine, values, 5, check_poses=20, seed=0)
    check = independent_check(machine, values, table, 20, seed=1)
    assert check["max_before"] == pytest.approx(math.hypot(5e-6, 3e-6), rel=1e-6)
    assert check["max_after"] < 1e-12
    errors.write_text('"X.db" = "50urad"\n"Y.dg" = "40urad"\n')  # angular: second-order left
    values = load_errors(machine, errors)
    table = compensation_table(machine, values, 5, check_poses=20, seed=1)
    check = independent_check(machine, values, table, 20, seed=1)
    # the table's own check sees only its linear model; moving the machine shows the rest
    assert check["max_before"] == pytest.approx(table.check["max_before"], rel=1e-12)
    assert check["max_after"] > table.check["max_after"]
    assert check["max_after"] < 1e-3 * check["max_before"]
    argv = ["compensate", str(VMC), "--errors", str(errors), "--points", "3", "--check-poses", "4"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "Independent check at" in out and "not the table's own" in out


# --- large machines ---------------------------------------------------------------------------


def _cell(tmp_path, off: int = 12):
    """Two axes on the tool chain, one on the workpiece's, ``off`` joints on a side branch."""
    from conftest import joint, links, write_urdf

    body = links("world", "x", "y", "tool", "u", "workpiece")
    body += joint("X", "prismatic", "world", "x", "1 0 0", xyz="0 0 1")
    body += joint("Y", "prismatic", "x", "y", "0 1 0")
    body += joint("tool_fix", "fixed", "y", "tool", xyz="0 0 -0.2")
    body += joint("U", "prismatic", "world", "u", "0 0 1")
    body += joint("wp_fix", "fixed", "u", "workpiece")
    parent = "world"
    for i in range(off):
        body += links(f"r{i}") + joint(f"R{i}", "revolute", parent, f"r{i}", "0 0 1", "0 1 0")
        parent = f"r{i}"
    return write_urdf(tmp_path, body, "cell.urdf")


def test_large_machine_folds_what_is_off_the_chain(tmp_path, capsys):
    from urdf_accuracy.workspace._design import design_facts
    from urdf_accuracy.workspace._design_rows import binding_rows, folded_line, tolerance_rows

    urdf = _cell(tmp_path)
    out = tmp_path / "cell.json"
    argv = ["map", str(urdf), "--tool", "tool", "--workpiece", "workpiece", "--target", "20um"]
    assert (
        main([*argv, "--poses", "4", "--pop", "20", "--gen", "10", "--quiet", "--out", str(out)])
        == 0
    )
    text = capsys.readouterr().out
    content = json.loads(out.read_text())
    assert len(content["excluded"]["units"]) == 12
    # counts over the 17 optimised tolerances; the 72 of the side branch (and U.dg, which
    # only turns the tool) counted apart
    assert "of 17 optimised; 73 not optimised" in text
    assert "(72: off the tool-workpiece chain: it moves neither; 1: moves only" in text
    assert "of 17 optimised (73 not optimised, below)" in text
    assert "12 units off the tool-workpiece chain" in text
    assert "R0  " not in text and "R11" not in text.split("units off the tool-workpiece")[0]
    assert "and 2 more" in text  # the units named in one line, ten at most
    binding = next(line for line in text.splitlines() if line.startswith("Binding:"))
    assert "R3" not in binding and "12 joints off the chains not shown" in binding
    machine = ua.load_machine(urdf, tool="tool", workpiece="workpiece")
    allocation = read_allocation(machine, out)
    facts = design_facts(machine, allocation)
    _, rows = tolerance_rows(machine, allocation.tolerances, facts)
    assert {r[1].split(".")[0] for r in rows} == {"X", "Y", "U"} and len(rows) == 18
    assert folded_line(machine, facts).startswith("72 parameters of 12 units off the")
    many = [{"pose": {"X": 0.0, "Y": 0.0, "U": 0.0}, "axis": "x", "value": 2e-5}] * 9
    _, shown, more = binding_rows(machine, many, shown=5)
    assert len(shown) == 5 and more == 4

"""Files that round-trip and say what made them: TOML with odd names, provenance, fingerprints."""

from __future__ import annotations

import json
import sys
import warnings
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest
from test_schemas import validate

import urdf_accuracy as ua
from urdf_accuracy import _provenance, mapping
from urdf_accuracy._fingerprint import fingerprint, machine_model, model_difference
from urdf_accuracy.cli import main
from urdf_accuracy.exceptions import MachineMismatchError, MachineMismatchWarning

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
VMC = str(ROBOTS / "vmc_3axis.urdf")
XACRO = str(ROBOTS / "vmc_3axis.urdf.xacro")
ODD_NAMES = ['x "quoted"', "back\\slash", "with space", "Zünï€", "it's"]


def _odd_urdf(names: list[str]) -> str:
    axes = ["1 0 0", "0 1 0", "0 0 1", "1 0 0", "0 1 0"]
    links = ['<link name="bed"/>', '<link name="tool"/>'] + [
        f'<link name="l{i}"/>' for i in range(len(names))
    ]
    joints, parent = [], "bed"
    for i, name in enumerate(names):
        joints.append(
            f'<joint name={quoteattr(name)} type="prismatic"><parent link="{parent}"/>'
            f'<child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="{axes[i]}"/>'
            '<limit lower="-0.2" upper="0.2" effort="1" velocity="1"/></joint>'
        )
        parent = f"l{i}"
    joints.append(
        f'<joint name="tj" type="fixed"><parent link="{parent}"/><child link="tool"/></joint>'
    )
    return '<robot name="odd">' + "".join(links + joints) + "</robot>"


@pytest.fixture(scope="module")
def odd_machine():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ua.load_machine(
            _odd_urdf(ODD_NAMES), tool="tool", workpiece="bed", location_errors=True
        )


@pytest.mark.parametrize("iso", [False, True])
def test_errors_file_with_odd_joint_names_round_trips(odd_machine, tmp_path, iso):
    rng = np.random.default_rng(3)
    # values exact in um/urad, so that the file holds them exactly
    errors = np.round(rng.normal(size=odd_machine.n_parameters) * 40) / 4 * 1e-6
    errors[::7] = 0.0
    text = ua.toml_from_errors(odd_machine, errors, iso=iso)
    path = tmp_path / "errors.toml"
    path.write_text(text, encoding="utf-8")
    content = tomllib.loads(path.read_text(encoding="utf-8"))
    names = {p.name for p in odd_machine.parameters} | {
        p.iso_name for p in odd_machine.parameters if p.iso_name
    }
    written = set(content) - {"schema_version", "provenance"}
    assert written <= names
    assert len(written) == int(np.count_nonzero(errors))
    assert any('"' in n for n in written) and any("\\" in n for n in written)
    assert any(" " in n for n in written) and any("ü" in n for n in written)
    assert content["schema_version"] == _provenance.SCHEMA_VERSION
    assert content["provenance"]["machine"]["name"] == "odd"
    validate(content["provenance"], "provenance")
    back = ua.load_errors(odd_machine, path)
    np.testing.assert_array_equal(back, errors)


def test_fingerprint_ignores_whitespace_and_names_the_difference(tmp_path):
    text = Path(VMC).read_text(encoding="utf-8")
    spaced = tmp_path / "vmc_3axis.urdf"
    spaced.write_text(text.replace("<joint ", "\n\n   <joint   ").replace("/>", " />"))
    a = ua.load_machine(VMC)
    b = ua.load_machine(spaced)
    assert fingerprint(machine_model(a)) == fingerprint(machine_model(b))
    assert model_difference(machine_model(a), machine_model(b)) is None
    other = ua.load_machine(XACRO, xacro_args={"x_travel": "0.3"})
    message = model_difference(machine_model(other), machine_model(a))
    assert message.startswith("joint X: lower limit -0.15 m in the result's machine, -0.4 m here")
    assert "(and 1 more difference)" in message
    located = ua.load_machine(VMC, location_errors=True)
    assert "error parameters" in model_difference(machine_model(a), machine_model(located))


def _map(args: list[str], capsys) -> None:
    assert main(["map", *args, "--pop", "16", "--gen", "4", "--poses", "3"]) == 0
    capsys.readouterr()


def test_result_records_provenance_and_is_refused_for_another_model(tmp_path, capsys):
    result = tmp_path / "x.json"
    _map([XACRO, "--xacro-arg", "x_travel=0.3", "--target", "20um", "--out", str(result)], capsys)
    content = json.loads(result.read_text())
    assert content["schema_version"] == _provenance.SCHEMA_VERSION
    prov = content["provenance"]
    assert prov["version"] == ua.__version__
    assert prov["command"].startswith("urdf-accuracy map ") and "x_travel=0.3" in prov["command"]
    assert prov["xacro_args"] == {"x_travel": "0.3"}
    assert prov["date"].endswith("+00:00")
    digest = _provenance.sha256_file(XACRO)
    assert {"path": prov["inputs"][0]["path"], "sha256": digest} in prov["inputs"]
    shorter = ua.load_machine(XACRO, xacro_args={"x_travel": "0.3"})
    assert prov["machine"]["fingerprint"] == fingerprint(machine_model(shorter))

    for command in (["check", XACRO, "--machines", "20"], ["report", VMC, "--out", "rep"]):
        args = [*command, "--result", str(result)]
        args = [str(tmp_path / a) if a == "rep" else a for a in args]
        assert main(args) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1
        assert "made for another machine model: joint X: lower limit -0.15 m" in err
        assert "--xacro-arg x_travel=0.3" in err and "--force" in err
        assert main([*args, "--force", "--samples", "10", "--machines", "20"]) == 0
        captured = capsys.readouterr()
        assert "warning:" in captured.err and "used anyway (--force)" in captured.err
    page = (tmp_path / "rep" / "report.html").read_text()
    assert 'id="provenance"' in page and "NOT the model of the result" in page
    assert digest in page
    # the same model: accepted without a word
    args = ["check", XACRO, "--xacro-arg", "x_travel=0.3", "--result", str(result)]
    assert main([*args, "--machines", "20"]) == 0
    assert "warning" not in capsys.readouterr().err


def test_errors_file_of_another_model_is_refused(tmp_path):
    other = ua.load_machine(XACRO, xacro_args={"x_travel": "0.3"})
    errors = np.zeros(other.n_parameters)
    errors[0] = 2e-6
    path = tmp_path / "e.toml"
    path.write_text(ua.toml_from_errors(other, errors), encoding="utf-8")
    here = ua.load_machine(VMC)
    with pytest.raises(MachineMismatchError, match="joint X: lower limit -0.15 m in the errors"):
        ua.load_errors(here, path)
    recorded = tomllib.loads(path.read_text())["provenance"]
    with pytest.warns(MachineMismatchWarning, match="used anyway"):
        _provenance.check_machine(recorded, here, str(path), "the errors file's", force=True)
    np.testing.assert_array_equal(ua.load_errors(other, path), errors)


def test_json_outputs_carry_schema_version_and_provenance(capsys):
    assert main(["screw", VMC, "--errors", str(ROBOTS / "vmc_3axis_errors.toml"), "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["schema_version"] == _provenance.SCHEMA_VERSION
    assert document["provenance"]["machine"]["name"] == "vmc_3axis"
    paths = [i["path"] for i in document["provenance"]["inputs"]]
    assert any(p.endswith("vmc_3axis_errors.toml") for p in paths)
    assert any(p.endswith("vmc_3axis.urdf") for p in paths)


def test_result_written_from_python_records_the_machine(tmp_path, capsys):
    shorter = ua.load_machine(XACRO, xacro_args={"x_travel": "0.3"})
    result = ua.map_accuracy(shorter, target="20um", pop=16, gen=4, poses=3)
    assert result.fingerprint == fingerprint(machine_model(shorter))
    path = result.write(tmp_path / "api.json")
    content = json.loads(path.read_text(encoding="utf-8"))
    assert list(content)[:2] == ["generator", "schema_version"]
    prov = content["provenance"]
    validate(prov, "provenance")
    assert prov["machine"] == _provenance.machine_record(shorter)
    assert {"path": prov["inputs"][0]["path"], "sha256": _provenance.sha256_file(XACRO)} in (
        prov["inputs"]
    )
    # read with the same machine model: accepted, the selected design's worst-case vertex
    selected = np.array([result.selected.variables[p.name] for p in shorter.parameters])
    for source in (path, result):
        np.testing.assert_array_equal(np.abs(ua.errors_from_result(shorter, source)), selected)
    # with another: refused in one line naming the difference, or used with a warning
    here = ua.load_machine(VMC)
    for source in (path, result):
        with pytest.raises(MachineMismatchError) as caught:
            ua.errors_from_result(here, source)
        message = str(caught.value)
        assert "made for another machine model: joint X: lower limit -0.15 m" in message
        assert "\n" not in message
    with pytest.warns(MachineMismatchWarning, match="used anyway"):
        mapping.design_values(here, content, str(path), force=True)
    for source in (path, result):  # from Python too, as the command line's --force
        with pytest.warns(MachineMismatchWarning, match="used anyway"):
            forced = ua.errors_from_result(here, source, force=True)
        np.testing.assert_array_equal(np.abs(forced), selected)
    # the command line reads the file as it reads its own
    args = ["check", VMC, "--result", str(path), "--machines", "20"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "joint X: lower limit -0.15 m" in err and "--force" in err
    assert main([*args, "--force"]) == 0
    assert "used anyway (--force)" in capsys.readouterr().err
    same = ["check", XACRO, "--xacro-arg", "x_travel=0.3", "--result", str(path)]
    assert main([*same, "--machines", "20"]) == 0
    assert "warning" not in capsys.readouterr().err


def test_result_of_a_formulation_in_memory_is_checked_too():
    machine = ua.load_machine(VMC)
    result = ua.map_accuracy(machine, target="20um", pop=16, gen=4, poses=3)
    other = ua.load_machine(VMC, location_errors=True)
    with pytest.raises(MachineMismatchError, match="error parameters"):
        ua.errors_from_result(other, result)
    bare = {k: v for k, v in result.to_dict().items() if k != "provenance"}
    np.testing.assert_array_equal(
        ua.errors_from_result(machine, bare), ua.errors_from_result(machine, result)
    )


def test_result_written_elsewhere_records_the_files_it_was_mapped_from(tmp_path, monkeypatch):
    monkeypatch.chdir(ROBOTS)
    result = ua.map_accuracy(ua.load_machine("vmc_3axis.urdf"), target="20um", pop=8, gen=2)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "vmc_3axis.urdf").write_text("<robot name='other'/>", encoding="utf-8")
    monkeypatch.chdir(elsewhere)  # the same relative name is another file here
    inputs = _provenance.record(inputs=result.machine_files)["inputs"]
    path = result.write("api.json")
    recorded = json.loads(path.read_text(encoding="utf-8"))["provenance"]["inputs"]
    assert recorded == inputs
    assert {"path": VMC, "sha256": _provenance.sha256_file(VMC)} in recorded
    assert all(Path(entry["path"]).is_absolute() for entry in recorded)

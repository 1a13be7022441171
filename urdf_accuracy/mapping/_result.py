"""The result of an accuracy mapping: Pareto set and front, selected design, JSON and CSV."""

from __future__ import annotations

import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._json import json_ready
from .._outputs import CSV_MARK, GENERATOR, check_output, write_text
from .._provenance import stamp
from ._formulation import Explanation, ResultDetails, format_value, target_text


@dataclass(frozen=True)
class UnitAccuracy:
    """The accuracy one meta-action unit must have (a row of the paper's Table 1).

    Attributes:
        name: The unit (joint) name.
        components: ``{component: value}`` (``dx dy dz da db dg``, and any further parameters).
        component_units: ``{component: unit}`` (``"mm"``/``"rad"`` for the paper formulation,
            ``"m"``/``"rad"`` for the tolerance formulation).
        value: The synthesised value of the unit.
        value_unit: Its unit.
        value_meaning: What the synthesised value is.
        status: ``{component: "lower" | "upper" | "free"}``: at its lower bound, its upper
            bound, or between.
    """

    name: str
    components: dict[str, float]
    component_units: dict[str, str]
    value: float
    value_unit: str
    value_meaning: str
    status: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return dict(self.__dict__)


@dataclass(frozen=True)
class MappingDesign:
    """One design: its objectives, variables and further measures.

    Attributes:
        objectives: ``{objective name: value}`` (see :attr:`MappingResult.objective_units`).
        variables: ``{parameter name: value}`` in the result's variable units.
        measures: Further figures (``m_E``, ``d_E`` for the paper formulation; the worst-case
            ``orientation`` for the tolerance formulation).
        units: The per-unit table (the selected design only; otherwise empty).
    """

    objectives: dict[str, float]
    variables: dict[str, float]
    measures: dict[str, float] = field(default_factory=dict)
    units: tuple[UnitAccuracy, ...] = ()

    def to_dict(self) -> dict[str, object]:
        """JSON-ready; ``units`` only where there is a table."""
        out: dict[str, object] = {
            "objectives": self.objectives,
            "variables": self.variables,
            "measures": self.measures,
        }
        if self.units:
            out["units"] = [u.to_dict() for u in self.units]
        return out


@dataclass(frozen=True, eq=False, repr=False)
class MappingResult:
    """The outcome of :func:`~urdf_accuracy.map_accuracy`.

    Attributes:
        formulation: ``"paper"`` or ``"tolerance"``.
        settings: Every setting of the run, the seed included, so that it can be repeated.
        objective_names: The two objectives (``("f1", "cost")`` or ``("cost", "accuracy")``).
        objective_units: ``{objective: unit}``.
        parameter_names: The variables, ``<joint>.<component>``.
        variable_units: The unit of each variable.
        pareto_set: The non-dominated feasible designs, shape (K, N).
        pareto_front: Their objectives, shape (K, 2).
        measures: ``{name: values shape (K,)}`` of further figures of the designs.
        measure_units: ``{name: unit}``.
        selected_index: Row of the selected design.
        selection: The selection rule, ``"cheapest"`` or ``"knee"``.
        selected_units: The per-unit table of the selected design.
        evaluations: Designs evaluated by NSGA-II.
        poses: The poses of the worst case (tolerance formulation), ``[{joint: SI}]``.
        reference_front: The exact front (tolerance formulation), shape (L, 2).
        reference_set: Its designs, shape (L, N).
        hypervolume_ratio: Hypervolume of the NSGA-II front over that of the reference front.
        hypervolume_reference_point: The common reference point, in objective units.
        paper_design: The paper's reported design, evaluated (paper formulation on the paper's
            machine), as a :class:`MappingDesign`; else None.
        wall_time: Seconds the mapping took.
        iso_names: The ISO 230 name of each parameter (None where it has none), in the order
            of ``parameter_names``.
        target: The target: ``{"quantity", "value", "unit", "metric", ...}`` (SI for the
            tolerance formulation, with ``orientation``, ``loosest_accuracy`` and
            ``loosest_meets_target``).
        exact_at_target: The exact optimum at the target, ``{"cost", "accuracy",
            "variables", "marginal_cost_per_um", "loosest_meets_target", "gap_percent"}``
            (gap: the selected design's cost over it, in percent), or None.
        excluded: ``{"units", "parameters", "reasons"}`` left out of the optimisation (held at
            their upper bound): no effect on the tool relative to the workpiece.
        explanation: Why the selected design is what it is (bound statuses, binding poses and
            axes, marginal cost).
        details: What the formulation adds (the catalogue's
            :class:`~urdf_accuracy.mapping.CatalogueDetails`: grades, bill of parts,
            reference), merged into the JSON; or None.
        machine_record: The machine model's ``{"name", "fingerprint", "model"}``
            (:func:`urdf_accuracy._provenance.machine_record`), which :meth:`write` records, so
            that the file is refused for another machine model; None: not known.
        machine_files: The files the machine was read from (URDF, sidecar, tables), as
            absolute paths, recorded with their SHA-256 by :meth:`write`.
    """

    formulation: str
    settings: dict[str, object]
    objective_names: tuple[str, str]
    objective_units: dict[str, str]
    parameter_names: tuple[str, ...]
    variable_units: tuple[str, ...]
    pareto_set: np.ndarray
    pareto_front: np.ndarray
    measures: dict[str, np.ndarray]
    measure_units: dict[str, str]
    selected_index: int
    selection: str
    selected_units: tuple[UnitAccuracy, ...]
    evaluations: int
    poses: list[dict[str, float]] | None = None
    reference_front: np.ndarray | None = None
    reference_set: np.ndarray | None = None
    hypervolume_ratio: float | None = None
    hypervolume_reference_point: tuple[float, float] | None = None
    paper_design: MappingDesign | None = None
    wall_time: float = 0.0
    iso_names: tuple[str | None, ...] = ()
    target: dict[str, object] = field(default_factory=dict)
    exact_at_target: dict[str, object] | None = None
    excluded: dict[str, object] = field(
        default_factory=lambda: {"units": [], "parameters": [], "reasons": {}}
    )
    explanation: Explanation = field(default_factory=Explanation)
    details: ResultDetails | None = None
    machine_record: dict[str, object] | None = None
    machine_files: tuple[str, ...] = ()

    @property
    def fingerprint(self) -> str | None:
        """The SHA-256 of the machine model the result was made for, or None."""
        return None if self.machine_record is None else self.machine_record.get("fingerprint")

    @property
    def metric(self) -> str | None:
        """``"axis"`` or ``"distance"`` (tolerance formulation), else None."""
        return self.target.get("metric")  # type: ignore[return-value]

    @property
    def selection_rule(self) -> str:
        """``"cheapest"`` or ``"knee"``."""
        return self.selection

    @property
    def bound_status(self) -> dict[str, str]:
        """The selected design's ``{parameter: "lower" | "upper" | "free"}``."""
        return self.explanation.bound_status

    @property
    def binding(self) -> list[dict[str, object]]:
        """The selected design's binding constraints ``[{"pose", "axis", "value"}]``."""
        return self.explanation.binding

    @property
    def marginal_cost_per_um(self) -> float | None:
        """``d cost / d target`` at the target (cost units per um), or None."""
        return self.explanation.marginal_cost_per_um

    def _summary(self) -> list[tuple[str, str]]:
        """``(label, text)`` rows of the short repr and the HTML table."""
        units = self.objective_units
        selected = self.pareto_front[self.selected_index]
        rows = [
            ("formulation", f"{self.formulation} ({self.settings.get('machine', '?')})"),
            ("target", target_text(self.target)),
            (
                f"selected ({self.selection})",
                ", ".join(
                    f"{n} {format_value(float(v), units.get(n))}"
                    for n, v in zip(self.objective_names, selected, strict=True)
                ),
            ),
            ("front", f"{len(self.pareto_front)} designs, {self.evaluations} evaluations"),
        ]
        if self.hypervolume_ratio is not None:
            rows.append(("hypervolume ratio", f"{self.hypervolume_ratio:.4f} (exact front)"))
        if self.exact_at_target is not None and "gap_percent" in self.exact_at_target:
            rows.append(("gap to exact", f"{float(self.exact_at_target['gap_percent']):+.2f} %"))
        run = self.settings.get("algorithm", "NSGA-II")
        rows.append(
            ("run", f"{run}, pop {self.settings.get('pop')}, {self.settings.get('gen')} gen, "
             f"seed {self.settings.get('seed')}, {self.wall_time:.2f} s")
        )  # fmt: skip
        return rows

    def __repr__(self) -> str:
        rows = self._summary()
        return "MappingResult(\n" + "".join(f"  {k}: {v}\n" for k, v in rows) + ")"

    def _repr_html_(self) -> str:
        """A short table for notebooks (the same rows as the repr)."""
        from html import escape

        body = "".join(
            f"<tr><th style='text-align:left'>{escape(k)}</th><td style='text-align:left'>"
            f"{escape(v)}</td></tr>"
            for k, v in self._summary()
        )
        return f"<table><caption>MappingResult</caption>{body}</table>"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MappingResult):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def design(self, i: int) -> MappingDesign:
        """Row i of the Pareto set as a design (with the unit table for the selected one)."""
        return MappingDesign(
            objectives={
                n: float(v) for n, v in zip(self.objective_names, self.pareto_front[i], strict=True)
            },
            variables={
                n: float(v) for n, v in zip(self.parameter_names, self.pareto_set[i], strict=True)
            },
            measures={n: float(v[i]) for n, v in self.measures.items()},
            units=self.selected_units if i == self.selected_index else (),
        )

    @property
    def front(self) -> list[MappingDesign]:
        """Every design of the Pareto set, in order of the first objective."""
        return [self.design(i) for i in range(len(self.pareto_front))]

    @property
    def selected(self) -> MappingDesign:
        """The selected design (the knee, or the cheapest)."""
        return self.design(self.selected_index)

    def to_dict(self) -> dict[str, object]:
        """The JSON document of the result (see ``docs/mapping.md`` for the schema).

        Its ``"generator": "urdf_accuracy"`` marks the file as ours: a re-run may replace it.
        """
        out: dict[str, object] = {
            "generator": GENERATOR,
            "formulation": self.formulation,
            "settings": self.settings,
            "objective_units": self.objective_units,
            "variable_units": dict(zip(self.parameter_names, self.variable_units, strict=True)),
            "iso_names": dict(zip(self.parameter_names, self.iso_names, strict=False)),
            "measure_units": self.measure_units,
            "front": [{k: v for k, v in d.to_dict().items() if k != "units"} for d in self.front],
            "selected": {
                **self.selected.to_dict(),
                "selection": self.selection,
                "bound_status": self.bound_status,
                "binding": self.binding,
                "marginal_cost_per_um": self.marginal_cost_per_um,
            },
            "metric": self.metric,
            "target": self.target,
            "selection_rule": self.selection,
            "exact_at_target": self.exact_at_target,
            "excluded": self.excluded,
            "evaluations": self.evaluations,
            "wall_time": self.wall_time,
        }
        if self.poses is not None:
            out["poses"] = self.poses
        if self.reference_front is not None:
            out["reference"] = [
                {
                    "objectives": {
                        n: float(v) for n, v in zip(self.objective_names, row, strict=True)
                    },
                    "variables": {
                        n: float(v) for n, v in zip(self.parameter_names, t, strict=True)
                    },
                }
                for row, t in zip(self.reference_front, self.reference_set, strict=True)
            ]
            out["hypervolume_ratio"] = self.hypervolume_ratio
            out["hypervolume_reference_point"] = dict(
                zip(self.objective_names, self.hypervolume_reference_point, strict=True)
            )
        if self.paper_design is not None:
            out["paper_design"] = self.paper_design.to_dict()
        if self.details is not None:
            _merge(out, self.details.to_dict())
        return json_ready(out)

    def to_json(self) -> str:
        """The JSON text of :meth:`to_dict`."""
        return json.dumps(self.to_dict(), indent=2, allow_nan=False)

    def to_csv(self) -> str:
        """The CSV text of the front: the mark line, then one row per design.

        The headers are ``name [unit]``; the first line is ``CSV_MARK``. A formulation
        with details of its own may write its own CSV (the catalogue: the bill of parts).
        """
        import csv  # (a result written as CSV only)

        own = None if self.details is None else self.details.to_csv()
        if own is not None:
            return own
        buffer = io.StringIO()
        buffer.write(CSV_MARK + "\n")
        writer = csv.writer(buffer, lineterminator="\n")
        headers = (
            ["design", "selected"]
            + [f"{n} [{self.objective_units[n]}]" for n in self.objective_names]
            + [f"{n} [{self.measure_units[n]}]" for n in self.measures]
            + [f"{n} [{u}]" for n, u in zip(self.parameter_names, self.variable_units, strict=True)]
        )
        writer.writerow(headers)
        for i in range(len(self.pareto_front)):
            writer.writerow(
                [i, int(i == self.selected_index)]
                + [repr(float(v)) for v in self.pareto_front[i]]
                + [repr(float(v[i])) for v in self.measures.values()]
                + [repr(float(v)) for v in self.pareto_set[i]]
            )
        return buffer.getvalue()

    def write(self, path: str | os.PathLike) -> Path:
        """Write the JSON (``.json``) or the CSV of the front (``.csv``) to a file.

        A file urdf_accuracy wrote may be replaced; any other is not. The JSON carries
        ``schema_version`` and ``provenance`` with the machine's fingerprint, as the command
        line's does: it is refused for another machine model.

        Raises:
            OutputFileError: The file ends in neither, its folder does not exist, or it
                exists and urdf_accuracy did not write it.
        """
        path = check_output(path, (".json", ".csv"), "output file")
        suffix = path.suffix.lower()
        if suffix == ".csv":
            return write_text(path, self.to_csv())
        document = stamp(
            self.to_dict(), inputs=self.machine_files, recorded_machine=self.machine_record
        )
        return write_text(
            path, json.dumps(document, indent=2, allow_nan=False, ensure_ascii=False) + "\n"
        )

    def plot(self, path: str | os.PathLike) -> Path:
        """Plot the front (with the reference and the paper's design where they apply)."""
        from ._plot import plot_front

        return plot_front(self, path)

    def reference_cost(self, accuracy: float) -> float | None:
        """The exact optimal cost at a position accuracy (m), interpolated on the reference."""
        if self.reference_front is None:
            return None
        ref = self.reference_front[np.argsort(self.reference_front[:, 1])]
        return float(np.interp(accuracy, ref[:, 1], ref[:, 0]))


def _merge(out: dict[str, object], extra: dict[str, object]) -> None:
    """Merge a formulation's details into the JSON document (see :class:`ResultDetails`)."""
    for key, value in extra.items():
        here = out.get(key)
        if isinstance(here, dict) and isinstance(value, dict):
            out[key] = {**here, **value}
        elif (
            isinstance(here, list)
            and isinstance(value, list)
            and len(here) == len(value)
            and all(isinstance(v, dict) for v in (*here, *value))
        ):
            out[key] = [{**a, **b} for a, b in zip(here, value, strict=True)]
        else:
            out[key] = value

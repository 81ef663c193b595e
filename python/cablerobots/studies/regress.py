"""Regression comparison against stored reference results (``cablerobots regress``).

Every example model of the library has its reference result next to it, as in the Modelica
Reference-FMUs: ``modelica/CableRobots/Examples/<Model>.csv`` (time and the model's outputs,
simulated over its ``experiment`` annotation). A run simulates each example's FMU the same way
and compares every output on the reference's time grid; the error of an output is its largest
deviation divided by its largest magnitude in the reference (with a floor ``atol``).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError
from ..library import FMUS_HELP

DEFAULT_RTOL = 1e-3
DEFAULT_ATOL = 1e-9


@dataclass
class Comparison:
    model: str
    variable: str
    max_abs_error: float
    scaled_error: float
    passed: bool


def reference_path(model: str, references: Path) -> Path:
    return references / f"{model.split('.')[-1]}.csv"


def read_reference(path: Path) -> pd.DataFrame:
    """A reference CSV: a strictly increasing ``time`` column and numeric output columns."""
    if not path.is_file():
        raise InputError(f"no reference result {path} (create it with cablerobots regress --update)")
    try:
        frame = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise InputError(f"reference {path} is not a readable CSV: {str(err).splitlines()[0]}") from None
    if "time" not in frame.columns or len(frame.columns) < 2:
        raise InputError(f"reference {path} needs a time column and at least one output column")
    numeric = frame.apply(pd.to_numeric, errors="coerce")
    bad = numeric.isna() & frame.notna()
    if bad.to_numpy().any() or numeric.isna().to_numpy().any():
        row = int(np.argwhere((bad | numeric.isna()).to_numpy())[0][0]) + 2
        raise InputError(f"reference {path} has a missing or non-numeric value at line {row}")
    if not np.all(np.diff(numeric["time"].to_numpy()) > 0):
        raise InputError(f"reference {path}: time is not strictly increasing")
    return numeric


def simulate_example(fmu: Path, mode: str) -> pd.DataFrame:
    """The example over its default experiment, its outputs at the experiment's interval."""
    from fmpy import read_model_description

    from ..fmu import simulate

    md = read_model_description(str(fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    if not outputs:
        raise InputError(f"{fmu.name} has no outputs to compare")
    exp = md.defaultExperiment
    interval = float(exp.stepSize) if exp is not None and exp.stepSize else None
    tolerance = 1e-8
    return simulate(fmu, mode, outputs=outputs, output_interval=interval, relative_tolerance=tolerance)


def compare(model: str, result: pd.DataFrame, reference: pd.DataFrame, rtol: float, atol: float) -> list[Comparison]:
    t_ref = reference["time"].to_numpy()
    t = result["time"].to_numpy()
    if t[0] > t_ref[0] + 1e-9 or t[-1] < t_ref[-1] - 1e-9:
        raise InputError(f"{model}: the simulation covers [{t[0]:g}, {t[-1]:g}] s, "
                         f"the reference [{t_ref[0]:g}, {t_ref[-1]:g}] s")
    out = []
    for name in reference.columns:
        if name == "time":
            continue
        if name not in result.columns:
            out.append(Comparison(model, name, float("inf"), float("inf"), False))
            continue
        simulated = np.interp(t_ref, t, result[name].to_numpy())
        expected = reference[name].to_numpy()
        error = float(np.max(np.abs(simulated - expected)))
        scale = max(float(np.max(np.abs(expected))), atol)
        scaled = error / scale
        out.append(Comparison(model, name, error, scaled, bool(scaled <= rtol)))
    return out


def plot(model: str, result: pd.DataFrame, reference: pd.DataFrame, path: Path, limit: int = 6) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import save_figure

    names = [c for c in reference.columns if c != "time"][:limit]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.2 * len(names)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        ax.plot(reference["time"], reference[name], "k-", lw=2, alpha=0.4, label="reference")
        if name in result:
            ax.plot(result["time"], result[name], "r--", lw=1, label="this run")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(f"{model}: this run vs reference")
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    return save_figure(fig, path)


def run(models: list[str] | None = None, out: Path | str = "results/regress", references: Path | None = None,
        mode: str = "me", update: bool = False, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
        fmu_dir: Path | str | None = None, backend: str = "auto") -> tuple[pd.DataFrame, bool]:
    """Compare (or with ``update``, rewrite) the references; returns the table and whether all passed."""
    from ..export import ensure_fmu
    from ..library import default_library, example_models
    from ..output import write_csv, write_json

    library = default_library()
    references = Path(references) if references else library / "Examples"
    models = models or example_models(library)
    out = Path(out)
    rows: list[Comparison] = []
    for i, model in enumerate(models, 1):
        print(f"[{i}/{len(models)}] {model}", file=sys.stderr, flush=True)
        fmu = ensure_fmu(library, model, fmu_dir, backend=backend)
        result = simulate_example(fmu, mode)
        if update:
            write_csv(result, reference_path(model, references), float_format="%.12g")
            continue
        reference = read_reference(reference_path(model, references))
        found = compare(model, result, reference, rtol, atol)
        rows += found
        plot(model, result, reference, out / f"{model.split('.')[-1]}.png")
    table = pd.DataFrame([r.__dict__ for r in rows],
                         columns=["model", "variable", "max_abs_error", "scaled_error", "passed"])
    passed = bool(table["passed"].all()) if len(table) else True
    if not update:
        write_csv(table, out / "regress.csv")
        write_json({"passed": passed, "rtol": rtol, "atol": atol, "mode": mode,
                    "models": models, "failures": table[~table["passed"]].to_dict("records")},
                   out / "summary.json")
    return table, passed


def _command(args: argparse.Namespace) -> int:
    table, passed = run(args.model, args.out, Path(args.references) if args.references else None, args.mode,
                        args.update, args.rtol, args.atol, args.fmus, args.backend)
    if args.update:
        print("references updated")
        return 0
    worst = table.sort_values("scaled_error", ascending=False).groupby("model").head(1)
    for row in worst.itertuples(index=False):
        print(f"{row.model}: worst {row.variable} scaled error {row.scaled_error:.2e} "
              f"({'ok' if row.passed else 'FAIL'})")
    failed = table[~table["passed"]]
    if len(failed):
        print(f"FAIL: {len(failed)} outputs beyond rtol {args.rtol:g}: " +
              ", ".join(f"{r.model.split('.')[-1]}.{r.variable}" for r in failed.itertuples(index=False)))
        return 1
    print(f"PASS: {len(table)} outputs of {table['model'].nunique()} models within rtol {args.rtol:g}")
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("regress", help="compare the examples with their stored reference results")
    p.add_argument("--model", action="append", help="only this model (repeatable)")
    p.add_argument("--out", default="results/regress")
    p.add_argument("--references", help="folder of reference CSVs (default: next to the examples)")
    p.add_argument("--mode", default="me", choices=["me", "cs"])
    p.add_argument("--update", action="store_true", help="rewrite the reference results from this run")
    p.add_argument("--rtol", type=float, default=DEFAULT_RTOL, help="allowed error relative to each output's magnitude")
    p.add_argument("--atol", type=float, default=DEFAULT_ATOL, help="floor of that magnitude")
    p.add_argument("--fmus", help=FMUS_HELP)
    p.add_argument("--backend", default="auto", choices=["auto", "builtin", "openmodelica"])
    p.set_defaults(func=_command)

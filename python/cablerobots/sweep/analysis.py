"""Which parameter moves each metric, and by how much: numbers for summary.json and figures.

For each metric, over the successful runs, a linear regression on all swept parameters at once
(in log for a log-scaled range) gives

- ``effect``: the change of the metric across the parameter's whole range (its regression
  coefficient times max - min), the other parameters held: in the metric's own unit;
- ``src``: the standardised regression coefficient (coefficient · std(x)/std(y)); with a
  Latin hypercube, sum(src²) ≈ r2 is the share of the variance the linear model explains;
- ``spearman``: the rank correlation of the metric with the parameter alone (any monotonic
  effect, linear or not).

With no more runs than parameters + 1 the regression on all of them is undetermined; each
parameter's effect then comes from a regression on it alone (``model`` says which was used).
Parameters with a single value in the runs are left out. A list of names (stiffnessRule) enters
as its position in the list (0, 1, ...): with two names, ``effect`` is the change from the first
to the second.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .spec import ParameterSpec

BINS = 5  # of a range in the figures: the mean and spread of the metric in each fifth


def numeric(frame: pd.DataFrame, p: ParameterSpec) -> np.ndarray:
    """The column of ``p`` as numbers: its values, or for a list of names their positions in it."""
    if p.is_names:
        return frame[p.name].map({name: float(k) for k, name in enumerate(p.choices)}).to_numpy(dtype=float)
    return frame[p.name].to_numpy(dtype=float)


def _design(frame: pd.DataFrame, parameters: Sequence[ParameterSpec]) -> tuple[list[ParameterSpec], np.ndarray]:
    used, columns = [], []
    for p in parameters:
        x = numeric(frame, p)
        if np.unique(x).size < 2:
            continue
        used.append(p)
        columns.append(np.log(x) if p.is_range and p.scale == "log" else x)
    return used, (np.column_stack(columns) if columns else np.empty((len(frame), 0)))


def _span(p: ParameterSpec, x: np.ndarray) -> float:
    if p.is_range:
        low, high = p.bounds
        return math.log(high / low) if p.scale == "log" else high - low
    return float(np.ptp(x))


def sensitivity(frame: pd.DataFrame, parameters: Sequence[ParameterSpec], metric: str) -> dict:
    """The effect, src and Spearman correlation of each parameter on ``metric`` (module doc)."""
    from scipy.stats import spearmanr

    y_all = frame[metric].to_numpy(dtype=float)
    rows = frame[np.isfinite(y_all)]
    y = rows[metric].to_numpy(dtype=float)
    used, x = _design(rows, parameters)
    result: dict[str, Any] = {"runs": int(len(y)), "model": None, "r2": None, "parameters": {}, "ranking": []}
    if not used or len(y) < 2:
        return result
    sx, sy = x.std(axis=0), y.std()
    z = (x - x.mean(axis=0)) / sx
    ys = (y - y.mean()) / sy if sy > 0 else np.zeros_like(y)
    if len(y) > len(used) + 1:
        result["model"] = "all parameters at once"
        design = np.column_stack([np.ones(len(y)), z])
        coefficients, *_ = np.linalg.lstsq(design, ys, rcond=None)
        src = coefficients[1:]
        residual = ys - design @ coefficients
        result["r2"] = float(1.0 - residual @ residual / len(y)) if sy > 0 else None
    else:
        result["model"] = "each parameter alone (too few runs for all at once)"
        src = (z * ys[:, None]).mean(axis=0)  # the slope of ys on each z alone
    for k, p in enumerate(used):
        entry = {"effect": float(src[k] * sy / sx[k] * _span(p, x[:, k])), "src": None, "spearman": None}
        if sy > 0:
            entry["src"] = float(src[k])
        if sy > 0:
            rho = spearmanr(x[:, k], y).statistic
            entry["spearman"] = None if not np.isfinite(rho) else float(rho)
        result["parameters"][p.name] = entry
    result["ranking"] = sorted(result["parameters"],
                               key=lambda n: -abs(result["parameters"][n]["effect"] or 0.0))
    return result


def metric_statistics(frame: pd.DataFrame, metric: str) -> dict:
    y = frame[metric].to_numpy(dtype=float)
    y = y[np.isfinite(y)]
    if y.size == 0:
        return {"runs": 0}
    return {"runs": int(y.size), "min": float(y.min()), "max": float(y.max()), "mean": float(y.mean()),
            "std": float(y.std(ddof=1)) if y.size > 1 else 0.0, "spread": float(np.ptp(y))}


def _binned(p: ParameterSpec, x: np.ndarray, y: np.ndarray):
    """(centre, mean, std) of y per value of a list, or per fifth of a range."""
    if not p.is_range:
        groups = [(v, y[x == v]) for v in sorted(np.unique(x))]
    else:
        edges = np.quantile(x, np.linspace(0, 1, BINS + 1))
        index = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, BINS - 1)
        groups = [(float(np.mean(x[index == b])), y[index == b]) for b in range(BINS) if np.any(index == b)]
    return (np.array([g[0] for g in groups]), np.array([g[1].mean() for g in groups]),
            np.array([g[1].std() for g in groups]))


def plot_metric(frame: pd.DataFrame, parameters: Sequence[ParameterSpec], metric: str, found: dict,
                path: Path, title: str) -> Path:
    """The metric against each parameter: every run, and the mean ± std per bin (the spread)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    from ..output import save_figure

    shown = [p for p in parameters if frame[p.name].nunique() > 1] or list(parameters)
    columns = min(3, len(shown))
    rows = math.ceil(len(shown) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.3 * rows), squeeze=False, sharey=True)
    y = frame[metric].to_numpy(dtype=float)
    for ax, p in zip(axes.flat, shown):
        x = numeric(frame, p)
        good = np.isfinite(y)
        ax.plot(x[good], y[good], "o", ms=3.5, alpha=0.55, color="tab:blue", label="runs")
        if good.sum() >= 2 and np.unique(x[good]).size > 1:
            centre, mean, std = _binned(p, x[good], y[good])
            ax.errorbar(centre, mean, yerr=std, fmt="s-", color="tab:red", ms=4, capsize=3, lw=1.2,
                        label="mean ± std")
        if p.is_range and p.scale == "log":
            ax.set_xscale("log")
        entry = found.get("parameters", {}).get(p.name, {})
        effect = entry.get("effect")
        ax.set_title(f"{p.name}: effect {effect:+.3g}" if effect is not None else p.name, fontsize=9)
        ax.set_xlabel(p.name)
        if p.is_names:
            ax.set_xticks(range(len(p.choices)), p.choices)
        else:
            ax.xaxis.set_major_locator(MaxNLocator(4))  # long tick labels (0.01345) must not overlap
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(shown):]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel(metric)
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def plot_sensitivity(found: dict[str, dict], path: Path, title: str) -> Path:
    """One panel per metric: the effect of each parameter across its range, largest first."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import save_figure

    metrics = list(found)
    fig, axes = plt.subplots(len(metrics), 1, figsize=(7.5, 1.0 + 0.45 * max(
        (len(found[m]["parameters"]) for m in metrics), default=1) * len(metrics) + 0.6 * len(metrics)),
        squeeze=False)
    for ax, metric in zip(axes[:, 0], metrics):
        names = found[metric]["ranking"][::-1]
        effects = [found[metric]["parameters"][n]["effect"] or 0.0 for n in names]
        colors = ["tab:red" if e > 0 else "tab:blue" for e in effects]
        ax.barh(names, np.abs(effects), color=colors)
        for k, e in enumerate(effects):
            ax.text(abs(e), k, f" {e:+.3g}", va="center", fontsize=8)
        r2 = found[metric]["r2"]
        ax.set_title(f"{metric}: change across each parameter's range"
                     + (f" (linear model r² = {r2:.3f})" if r2 is not None else ""), fontsize=9)
        ax.set_xlabel(f"|effect| ({metric}; red: increases it, blue: decreases it)", fontsize=8)
        ax.grid(alpha=0.3, axis="x")
        ax.margins(x=0.25)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)

"""The HTML report of ``cablerobots regress``: a table of every compared signal and, for each
signal that moved, a plot of the reference, the result and the funnel's tube."""

from __future__ import annotations

import html
import re
from pathlib import Path

import numpy as np

from .funnel import SignalComparison

_STYLE = """
body { font-family: sans-serif; margin: 2em; color: #222; max-width: 1100px; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
.pass { color: #17693a; font-weight: bold; } .fail { color: #b3141b; font-weight: bold; }
.moved { color: #8a5a00; } table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: right; }
td:first-child, th:first-child { text-align: left; } tr.fail td { background: #fde8e8; }
tr.moved td { background: #fff6e0; } img { max-width: 100%; border: 1px solid #ddd; margin: 0.4em 0; }
.meta td { text-align: left; } .small { color: #666; font-size: 0.85em; }
"""


def _slug(text: str) -> str:
    return re.sub(r"[^0-9A-Za-z]+", "_", text).strip("_")


def plot_signal(comparison: SignalComparison, path: Path) -> Path:
    """Reference, result and tube of one signal (the points outside the tube marked)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import save_figure

    c = comparison
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 5), sharex=True, gridspec_kw={"height_ratios": [3, 1.4]})
    if c.lower is not None and c.upper is not None:
        grid = np.union1d(c.lower["x"].to_numpy(), c.upper["x"].to_numpy())
        low = np.interp(grid, c.lower["x"], c.lower["y"])
        high = np.interp(grid, c.upper["x"], c.upper["y"])
        top.fill_between(grid, low, high, color="tab:blue", alpha=0.25, lw=0, label="tube")
        bottom.fill_between(grid, low - np.interp(grid, c.x_ref, c.y_ref), high - np.interp(grid, c.x_ref, c.y_ref),
                            color="tab:blue", alpha=0.25, lw=0)
    top.plot(c.x_ref, c.y_ref, "k-", lw=1.2, label="reference")
    top.plot(c.x_ref, c.y_test, "r--", lw=1.0, label="this run")
    bottom.plot(c.x_ref, c.y_test - c.y_ref, "r-", lw=0.8)
    if c.lower is not None and c.upper is not None:
        outside = (c.y_test > np.interp(c.x_ref, c.upper["x"], c.upper["y"])) | \
                  (c.y_test < np.interp(c.x_ref, c.lower["x"], c.lower["y"]))
        if outside.any():
            top.plot(c.x_ref[outside], c.y_test[outside], "rx", ms=3, mew=0.8, label="outside the tube")
            bottom.plot(c.x_ref[outside], (c.y_test - c.y_ref)[outside], "rx", ms=3, mew=0.8)
    # the tube is wide where the signal is steep (its time tolerance): zoom on the deviation instead
    span = max(3 * c.tube.atoly, 1.5 * float(np.max(np.abs(c.y_test - c.y_ref))), 1e-300)
    bottom.set_ylim(-span, span)
    top.set_ylabel(c.signal)
    top.set_title(f"{c.case}.{c.signal}: {'passed' if c.passed else 'FAILED'} "
                  f"(max |result - reference| {c.max_deviation:.3g}, tube half-height {c.tube.atoly:.3g})")
    top.legend(fontsize=8, loc="best")
    bottom.set_ylabel("result - reference")
    bottom.set_xlabel("abscissa" if c.tube.atolx == 0 else "time (s)")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return save_figure(fig, path)


def write_html(comparisons: list[SignalComparison], out: Path, title: str, meta: dict[str, str]) -> Path:
    """report.html in ``out``, its plots in ``out/plots``."""
    from ..output import atomic_path

    out = Path(out)
    failed = [c for c in comparisons if not c.passed]
    moved = [c for c in comparisons if c.moved]
    verdict = (f'<span class="fail">FAIL</span>: {len(failed)} of {len(comparisons)} signals left their tube'
               if failed else f'<span class="pass">PASS</span>: all {len(comparisons)} signals within their tubes')
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>CableRobots regression: "
             f"{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
             f"<h1>CableRobots regression: {html.escape(title)}</h1>", f"<p>{verdict}; {len(moved)} moved.</p>",
             "<table class='meta'>" + "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(str(v))}</td></tr>"
                                              for k, v in meta.items()) + "</table>",
             "<p class='small'>Funnel comparison with pyfunnel: a tube of half-width 2e-3 of the time span and "
             "half-height 2e-3 of the signal's base (max - min + |min|, at least 1e-3) around each reference "
             "signal, as MSL's csv-compare sizes it. A signal counts as moved when it deviates by more than 1 % of "
             "its tube's half-height anywhere; only moved signals are plotted.</p>"]
    cases: dict[str, list[SignalComparison]] = {}
    for c in comparisons:
        cases.setdefault(c.case, []).append(c)
    for case, rows in cases.items():
        bad = sum(not r.passed for r in rows)
        parts.append(f"<h2 id='{_slug(case)}'>{html.escape(case)} "
                     f"<span class='{'fail' if bad else 'pass'}'>{'FAIL' if bad else 'ok'}</span></h2>")
        parts.append("<table><tr><th>signal</th><th>status</th><th>max |result - reference|</th>"
                     "<th>tube half-height</th><th>fraction of the tube</th><th>max distance outside</th></tr>")
        for r in rows:
            status, cls = ("FAIL", "fail") if not r.passed else ("moved", "moved") if r.moved else ("ok", "")
            parts.append(f"<tr class='{cls}'><td>{html.escape(r.signal)}</td><td>{status}"
                         f"{' (' + html.escape(r.note) + ')' if r.note else ''}</td><td>{r.max_deviation:.3g}</td>"
                         f"<td>{r.tube.atoly:.3g}</td><td>{r.tube_fraction:.3g}</td><td>{r.max_error:.3g}</td></tr>")
        parts.append("</table>")
        for r in rows:
            if r.moved and np.all(np.isfinite(r.y_test)):
                name = f"plots/{_slug(case)}__{_slug(r.signal)}.png"
                plot_signal(r, out / name)
                parts.append(f"<img src='{name}' alt='{html.escape(case)}.{html.escape(r.signal)}'>")
    parts.append("</body></html>\n")
    path = out / "report.html"
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(parts), encoding="utf-8")
    return path

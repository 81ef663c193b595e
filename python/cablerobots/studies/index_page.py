"""``results/index.html``: the page a user opens first. It shows what is in a results folder:
the CABLAR animation, how the FMUs were built, the sag test against Table 6, every trajectory
run's figures, the workspace map, the regression and the benchmark, each where it was run.

Everything is read from the folder itself (``report.json`` of ``cablerobots demo`` and the
studies' own files), so the page can be rebuilt at any time (``cablerobots report``) and shows
what ``regress`` or ``bench`` added later. The page works opened from disk: it links only files
beside it and loads nothing from elsewhere.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import html
import json
import os
import platform
import re
import zipfile
from pathlib import Path

import pandas as pd

from .run_figures import FIGURES
from .run_interference import FIGURE as INTERFERENCE_FIGURE

WORKSPACE_DIR = "workspace"  # where a workspace study writes its maps (PNG files)
REGRESS_DIR = "regress"
BENCH_DIR = "bench"
SAG_DIR = "sag"
BENCH_COLUMNS = {"case": "case", "group": "group", "simulated_s": "simulated (s)", "median_wall_s": "wall, median (s)",
                 "median_cpu_s": "CPU, median (s)", "real_time_factor": "real-time factor",
                 "ratio_to_fastest_in_group": "against the fastest of its group", "peak_rss_mb": "peak memory (MB)"}

_STYLE = """
body { font-family: sans-serif; margin: 0 auto; padding: 1em 2em 4em; color: #222; max-width: 1200px;
       line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; } h2 { font-size: 1.35em; margin-top: 2em; border-bottom: 2px solid #dde; }
h3 { font-size: 1.1em; margin-top: 1.5em; }
nav a { margin-right: 1em; } .small { color: #555; font-size: 0.9em; }
.pass { color: #17693a; font-weight: bold; } .fail { color: #b3141b; font-weight: bold; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
td, th { border: 1px solid #ccd; padding: 0.25em 0.7em; text-align: right; vertical-align: top; }
th { background: #f1f2f6; } td.left, th.left { text-align: left; }
figure { margin: 1em 0 1.6em; } figure img { max-width: 100%; border: 1px solid #dde; }
figcaption { font-size: 0.92em; color: #444; }
.animation { width: 100%; height: 860px; border: 1px solid #ccd; }
.headline { background: #f5f7fb; border: 1px solid #dde; padding: 0.6em 1em; }
.headline li { margin: 0.2em 0; } code { background: #f1f2f6; padding: 0 0.25em; }
"""


def _rel(path: Path, root: Path) -> str:
    return os.path.relpath(path, root).replace(os.sep, "/")


def _esc(value) -> str:
    return html.escape(str(value))


def _read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _figure(path: Path, root: Path, caption: str) -> str:
    """An image that links to its file."""
    src = _esc(_rel(path, root))
    return (f"<figure><a href='{src}'><img src='{src}' alt='{_esc(caption)}'></a>"
            f"<figcaption>{_esc(caption)} (<a href='{src}'>{_esc(path.name)}</a>)</figcaption></figure>")


def _table(header: list[str], rows: list[list[str]], left: int = 1) -> str:
    """An HTML table; the first ``left`` columns aligned left; cells are already escaped."""
    def cells(tag: str, values: list[str]) -> str:
        return "".join(f"<{tag}{' class=left' if k < left else ''}>{v}</{tag}>" for k, v in enumerate(values))
    return ("<table><tr>" + cells("th", header) + "</tr>"
            + "".join("<tr>" + cells("td", row) + "</tr>" for row in rows) + "</table>")


# ------------------------------------------------------------------------------ the build

def compiler_of(fmu: Path) -> str | None:
    """The compiler recorded in the FMU's binary (gcc's .comment, e.g. "GCC: (Debian 12.2.0-14)
    12.2.0"), None when the binary does not say."""
    try:
        with zipfile.ZipFile(fmu) as archive:
            for name in archive.namelist():
                if name.startswith("binaries/") and name.endswith((".so", ".dll", ".dylib")):
                    data = archive.read(name)
                    start = data.find(b"GCC: (")
                    if start >= 0:
                        return data[start:data.find(b"\0", start)].decode(errors="replace")
    except (OSError, zipfile.BadZipFile):
        return None
    return None


def build_rows(fmus: list[str]) -> list[list[str]]:
    """Per FMU: its file, the tool that generated it (backend and versions), its compiler."""
    from ..fmu import read_description

    rows = []
    for name in fmus:
        fmu = Path(name)
        try:
            md = read_description(fmu)
            tool, version = md.generationTool or "not recorded", md.fmiVersion
        except Exception:  # an FMU removed or rebuilt since: say so rather than fail the page
            tool, version = "(FMU not readable now)", ""
        rows.append([f"<code>{_esc(fmu.name)}</code>", _esc(tool), _esc(f"FMI {version}" if version else ""),
                     _esc(compiler_of(fmu) or "")])
    return rows


def _environment() -> str:
    from importlib.metadata import PackageNotFoundError, version

    parts = [f"Python {platform.python_version()}"]
    for package in ("cablerobots", "FMPy", "numpy", "scipy", "matplotlib"):
        try:
            parts.append(f"{package} {version(package)}")
        except PackageNotFoundError:
            pass
    return ", ".join(parts) + f"; {platform.system()} {platform.machine()}"


def _build_section(report: dict) -> list[str]:
    fmus = report.get("fmus") or []
    parts = ["<h2 id='build'>How the FMUs were built</h2>"]
    if not fmus:
        return parts + ["<p>No FMU list in report.json.</p>"]
    parts.append(_table(["FMU", "generated by (backend, versions)", "standard", "compiled by"], build_rows(fmus),
                        left=4))
    parts.append(f"<p class='small'>Simulated with {_esc(_environment())}.</p>")
    return parts


# ------------------------------------------------------------------------------ sag

def _sag_section(summary: dict | None, folder: Path, root: Path) -> list[str]:
    parts = ["<h2 id='sag'>Static sag against the experiment (Table 6)</h2>"]
    csv = folder / "sag.csv"
    if summary is None or not csv.is_file():
        return parts + ["<p>Not run (<code>cablerobots sag</code>).</p>"]
    p = summary["parameters"]
    parts.append(f"<p>The SagTest FMU (a horizontal cable, one end clamped, the other pulled by a dead weight) at "
                 f"rest at each length of Table 6: nElm = {p['nElm']}, cRot = {p['cRot']:.4g} N·m/rad, "
                 f"mSpec = {p['mSpec']:.5g} kg/m, T = {p['T']:g} N ({_esc(summary['mode'].upper())}).</p>")
    frame = pd.read_csv(csv)
    rows = [[f"{r.length_m:.2f}", f"{r.experiment_mm:.3f}", f"{r.paper_sim_mm:.3f}", f"{r.model_mm:.3f}",
             f"{abs(r.paper_sim_mm - r.experiment_mm):.3f}", f"{r.abs_error_mm:.3f}"]
            for r in frame.itertuples(index=False)]
    parts.append(_table(["length (m)", "experiment (mm)", "paper's simulation (mm)", "this model (mm)",
                         "paper's |error| (mm)", "our |error| (mm)"], rows, left=0))
    verdict = "pass" if summary["passed"] else "fail"
    parts.append(f"<p>Max |error| <b>{summary['max_abs_error_mm']:.3f} mm</b>, RMS {summary['rms_error_mm']:.3f} mm; "
                 f"the paper's simulation: {summary['paper_max_abs_error_mm']:.3f} / "
                 f"{summary['paper_rms_error_mm']:.3f} mm. Threshold {summary['threshold_mm']} mm (the paper's own "
                 f"maximum): <span class='{verdict}'>{verdict.upper()}</span>.</p>")
    if (folder / "sag.png").is_file():
        parts.append(_figure(folder / "sag.png", root, "Sag against cable length: experiment, the paper, this model"))
    return parts


# ------------------------------------------------------------------------------ runs

def _paper_statement(summary: dict) -> str:
    """What the paper a run is compared with states of it (the summary's ``paper``), or ""."""
    paper = summary.get("paper") or {}
    said = []
    if paper.get("x_wobble_m") is not None:
        said.append(f"the platform's x wobble within {paper['x_wobble_m'] * 1e3:g} mm")
    if paper.get("orientation_deg") is not None:
        said.append(f"its orientation overshoots within {paper['orientation_deg']:g}°")
    if not said:
        return ""
    return f"{paper.get('source') or 'The paper'} states " + " and ".join(said)


def trajectory_runs(root: Path, report: dict) -> list[tuple[str, Path, dict]]:
    """Every trajectory run in the folder: the subfolders with results.csv and summary.json, the
    demo's runs first (in its order, with its names)."""
    named = {Path(root, d).resolve(): name for name, d in (report.get("cablar_dirs") or {}).items()}
    found = []
    for folder in sorted(p for p in root.iterdir() if p.is_dir()):
        summary = _read_json(folder / "summary.json")
        if summary is None or not (folder / "results.csv").is_file() or "max_abs_x_dev_m" not in summary:
            continue
        found.append((named.get(folder.resolve(), folder.name), folder, summary))
    order = list(named.values())
    return sorted(found, key=lambda run: (order.index(run[0]) if run[0] in order else len(order), run[0]))


def _runs_section(runs: list[tuple[str, Path, dict]], root: Path) -> list[str]:
    parts = ["<h2 id='runs'>Trajectory runs (Figures 7–9)</h2>"]
    if not runs:
        return parts + ["<p>No trajectory run in this folder (<code>cablerobots cablar</code>).</p>"]
    planes = sorted({s["x_reference_plane_m"] for _, _, s in runs if s.get("x_reference_plane_m") is not None})
    if planes:
        parts.append("<p>x is the out-of-plane deviation from the platform's nominal plane x = "
                     + " m, ".join(f"{x:g}" for x in planes) + " m (the pulley plane).</p>")
    rows = []
    for name, folder, s in runs:
        rows.append([f"<a href='#{_esc(folder.name)}'>{_esc(name)}</a>", f"{s['duration_s']:g}",
                     f"{s['max_abs_x_dev_m'] * 1e3:.3f}", f"{s['max_abs_yz_tracking_error_m'] * 1e3:.2f}",
                     f"{s['max_abs_orientation_deg']:.3f}", f"{s['min_tension_N']:.1f} – {s['max_tension_N']:.1f}",
                     f"{s['slack_events']}", f"{s['wall_time_s']:.1f}"])
    parts.append(_table(["run", "simulated (s)", "max |x| (mm)", "max y–z error (mm)", "max |orientation| (°)",
                         "tensions (N)", "slack events", "wall time (s)"], rows))
    stated = {_paper_statement(s) for _, _, s in runs} - {""}
    parts += [f"<p class='small'>{_esc(statement)}.</p>" for statement in sorted(stated)]
    for name, folder, _ in runs:
        parts.append(f"<h3 id='{_esc(folder.name)}'>{_esc(name)}</h3>")
        if (folder / "animation.html").is_file():
            parts.append(f"<p>Animation: <a href='{_esc(_rel(folder / 'animation.html', root))}'>interactive 3-D "
                         "page</a>" + "".join(f", <a href='{_esc(_rel(v, root))}'>{v.suffix[1:].upper()} for "
                                              "slides</a>" for v in sorted(folder.glob("animation.*"))
                                              if v.suffix in (".gif", ".mp4")) + ".</p>")
        shown = {**FIGURES, INTERFERENCE_FIGURE: "Interference: the closest approach of every cable pair and of each "
                 "cable to the platform, straight and sagging cables"}
        for file, caption in shown.items():
            if (folder / file).is_file():
                parts.append(_figure(folder / file, root, caption))
    return parts


def _animation_section(runs: list[tuple[str, Path, dict]], root: Path) -> list[str]:
    """The first run with an animation, playing at the top of the page."""
    for name, folder, _ in runs:
        page = folder / "animation.html"
        if page.is_file():
            src = _esc(_rel(page, root))
            videos = [v for v in sorted(folder.glob("animation.*")) if v.suffix in (".gif", ".mp4")]
            links = "".join(f" · <a href='{_esc(_rel(v, root))}'>{v.suffix[1:].upper()} for slides</a>"
                            for v in videos)
            return [f"<h2 id='animation'>The robot moving: {_esc(name)}</h2>",
                    "<p>Drag to rotate, scroll to zoom. Each cable is drawn through its lumped masses, so the sag "
                    "shows (drawn larger by the factor shown; set it to 1 for true scale), and coloured by its "
                    f"tension. <a href='{src}'>Open the animation on its own</a>{links}.</p>",
                    f"<iframe class='animation' src='{src}' title='animation of {_esc(name)}'></iframe>"]
    return []


# ------------------------------------------------------------------------------ workspace, regression, bench

def _workspace_section(root: Path) -> list[str]:
    folder = root / WORKSPACE_DIR
    maps = sorted(folder.glob("*.png")) if folder.is_dir() else []
    if not maps:
        return []
    parts = ["<h2 id='workspace'>Workspace</h2>"]
    return parts + [_figure(m, root, m.stem.replace("_", " ")) for m in maps]


def regression_summary(root: Path) -> dict | None:
    """The regression run in ``root/regress``: its verdict and a row per case, None if not run."""
    summary = _read_json(root / REGRESS_DIR / "summary.json")
    csv = root / REGRESS_DIR / "regress.csv"
    if summary is None or not csv.is_file():
        return None
    table = pd.read_csv(csv)
    cases = []
    for case, rows in table.groupby("case", sort=False):
        cases.append({"case": case, "signals": len(rows), "failed": int((~rows["passed"].astype(bool)).sum()),
                      "moved": int(rows["moved"].astype(bool).sum()),
                      "largest_tube_fraction": float(rows["tube_fraction"].max())
                      if "tube_fraction" in rows else None})
    return {"passed": bool(summary.get("passed")), "backend": summary.get("backend"),
            "update": bool(summary.get("update")), "cases": cases}


def _regress_section(root: Path) -> list[str]:
    parts = ["<h2 id='regression'>Regression against the stored references</h2>"]
    found = regression_summary(root)
    if found is None:
        return parts + [f"<p>Not run into this folder: <code>make regress</code> (a few minutes) writes "
                        f"<code>{_esc(REGRESS_DIR)}/</code>, and this page shows it (rebuilt by "
                        "<code>cablerobots report</code>, or by regress itself).</p>"]
    verdict = "pass" if found["passed"] else "fail"
    signals = sum(c["signals"] for c in found["cases"])
    if found["update"]:
        parts.append("<p>The last run there rewrote the references (<code>--update</code>): the table shows what "
                     "changed against the old ones.</p>")
    parts.append(f"<p><span class='{verdict}'>{verdict.upper()}</span>: {len(found['cases'])} cases, {signals} "
                 f"signals, each in a funnel around its reference (backend {_esc(found['backend'])}). "
                 f"<a href='{REGRESS_DIR}/report.html'>The full report</a> plots every signal that moved.</p>")
    rows = [[_esc(c["case"]), str(c["signals"]), str(c["failed"]), str(c["moved"]),
             "" if c["largest_tube_fraction"] is None else f"{c['largest_tube_fraction']:.2g}"]
            for c in found["cases"]]
    parts.append(_table(["case", "signals", "outside the tube", "moved", "largest fraction of the tube"], rows))
    not_run = [name for name in _regression_case_names() if name not in {c["case"] for c in found["cases"]}]
    if not_run:
        parts.append(f"<p class='small'>Not in this run: {_esc(', '.join(not_run))} (<code>make regress</code> "
                     "runs every case).</p>")
    return parts


def _regression_case_names() -> list[str]:
    from .regress import all_cases

    return [case.name for case in all_cases()]


def _bench_section(root: Path) -> list[str]:
    data = _read_json(root / BENCH_DIR / "bench.json")
    csv = root / BENCH_DIR / "bench.csv"
    if data is None or not csv.is_file() or csv.stat().st_size == 0:
        return []
    table = pd.read_csv(csv)
    kind = "bench --quick" if data.get("quick") else "bench"
    parts = [f"<h2 id='bench'>Benchmark (<code>cablerobots {kind}</code>)</h2>"]
    if not data.get("complete", True):
        parts.append("<p class='fail'>Incomplete: " + _esc(", ".join(data.get("cases_pending", [])
                                                                       + list(data.get("cases_failed", {}))))
                     + " not finished.</p>")
    columns = [c for c in BENCH_COLUMNS if c in table]
    rows = [[_esc(row[c]) if isinstance(row[c], str) else ("" if pd.isna(row[c]) else f"{row[c]:.3g}")
             for c in columns] for _, row in table.iterrows()]
    parts.append(_table([BENCH_COLUMNS[c] for c in columns], rows, left=2))
    machine = data.get("machine") or {}
    load = machine.get("load_average_1min")
    parts.append(f"<p class='small'>{_esc(machine.get('cpus'))} CPUs, load average "
                 f"{'?' if load is None else f'{load:.1f}'} at the start; Python {_esc(machine.get('python'))}. "
                 "Times are wall-clock on that machine (<code>bench.csv</code> has every column).</p>")
    if (root / BENCH_DIR / "bench.png").is_file():
        parts.append(_figure(root / BENCH_DIR / "bench.png", root, "Benchmark"))
    return parts


# ------------------------------------------------------------------------------ the page

def _headline(report: dict, runs: list[tuple[str, Path, dict]], root: Path) -> list[str]:
    items = []
    sag = report.get("sag")
    if sag:
        verdict = "pass" if sag["passed"] else "fail"
        items.append(f"Sag test: max error {sag['max_abs_error_mm']:.3f} mm against the experiment (the paper's "
                     f"simulation {sag['paper_max_abs_error_mm']:.3f} mm): <span class='{verdict}'>"
                     f"{verdict.upper()}</span>")
    for name, _, s in runs:
        paper = s.get("paper") or {}
        wobble, orientation = paper.get("x_wobble_m"), paper.get("orientation_deg")
        items.append(f"{_esc(name)}: max |x| {s['max_abs_x_dev_m'] * 1e3:.2f} mm"
                     + ("" if wobble is None else f" (paper: within {wobble * 1e3:g} mm)")
                     + f", max |orientation| {s['max_abs_orientation_deg']:.2f}°"
                     + ("" if orientation is None else f" (paper: within {orientation:g}°)")
                     + f", y–z error {s['max_abs_yz_tracking_error_m'] * 1e3:.1f} mm")
    regress = regression_summary(root)
    if regress is not None:
        items.append(f"Regression: <span class='{'pass' if regress['passed'] else 'fail'}'>"
                     f"{'PASS' if regress['passed'] else 'FAIL'}</span>")
    return ["<ul class='headline'>" + "".join(f"<li>{i}</li>" for i in items) + "</ul>"] if items else []


NAV_NAMES = {"animation": "animation", "build": "build", "sag": "sag", "runs": "trajectory runs",
             "workspace": "workspace", "regression": "regression", "bench": "benchmark"}


def _nav(sections: list[list[str]]) -> str:
    """Links to the sections on the page (a section a folder lacks is left out, and its link)."""
    ids = [m.group(1) for section in sections if section and (m := re.match(r"<h2 id='([^']+)'>", section[0]))]
    return "<nav>" + "".join(f"<a href='#{i}'>{_esc(NAV_NAMES.get(i, i))}</a>" for i in ids) + "</nav>"


def write_index(root: Path | str) -> Path:
    """Write ``root/index.html`` from what is in ``root``; returns its path."""
    from ..output import atomic_path

    root = Path(root)
    report = _read_json(root / "report.json") or {}
    runs = trajectory_runs(root, report)
    generated = report.get("generated") or _dt.datetime.now().isoformat(timespec="seconds")
    body = [
        "<h1>CableRobots results</h1>",
        f"<p class='small'>Made by <code>cablerobots demo</code> on {_esc(generated)}; this page rebuilt "
        f"{_esc(_dt.datetime.now().isoformat(timespec='seconds'))}. Every figure is a PNG file beside this page: "
        "click one to open it alone. Othman et al. 2018 is the paper the robot and the tables come from.</p>",
    ]
    sections = [_animation_section(runs, root), _build_section(report),
                _sag_section(report.get("sag"), root / SAG_DIR, root), _runs_section(runs, root),
                _workspace_section(root), _regress_section(root), _bench_section(root)]
    body.append(_nav(sections))
    body += _headline(report, runs, root)
    for section in sections:
        body += section
    text = ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            "<meta name='viewport' content='width=device-width, initial-scale=1'><title>CableRobots results</title>"
            f"<style>{_STYLE}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
    path = root / "index.html"
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path


def refresh_index(study_out: Path | str) -> Path | None:
    """After a study wrote into a folder of a demo's results (``results/regress``): rebuild that
    results folder's index.html so it shows the new study; None when it is no such folder."""
    root = Path(study_out).resolve().parent
    if not (root / "report.json").is_file():
        return None
    return write_index(root)


def _command(args: argparse.Namespace) -> int:
    from ..errors import InputError

    root = Path(args.out)
    if not root.is_dir():
        raise InputError(f"results folder {root} does not exist (run cablerobots demo --out {root} first)")
    print(write_index(root))
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="rebuild index.html of a results folder from what is in it "
                       "(after regress or bench wrote into it, say)")
    p.add_argument("--out", default="results", help="results folder (default results)")
    p.set_defaults(func=_command)

"""Build time against robot size (``cablerobots bench``, issue R): cold builds of
``Robots.CableRobot`` at nCables x nElm = 4 x 2, 8 x 5 and 12 x 10, and the exponent of build
time in nCables x nElm fitted over them.

Each build is an export with the builtin backend into a fresh folder and an empty object cache
(every generated file compiled), so nothing of an earlier build is reused. The bench runs each
case in a process of its own; the stage timings are the exporter's (:class:`ExportReport`).
"""

from __future__ import annotations

import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

MODEL = "CableRobots.Robots.CableRobot"
SIZES = ((4, 2), (8, 5), (12, 10))  # (nCables, nElm)
GROUP = "build against robot size"
CASES = {f"build_{c}x{e}": (GROUP, f"cold build of Robots.CableRobot, nCables = {c}, nElm = {e} "
                                   "(builtin backend, empty object cache)")
         for c, e in SIZES}


def size_of(case: str) -> tuple[int, int]:
    """(nCables, nElm) of a case name ``build_<nCables>x<nElm>``."""
    cables, elements = case.removeprefix("build_").split("x")
    return int(cables), int(elements)


def _cpu_s() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def measure(case: str, work: Path) -> dict:
    """One cold build of the case's robot: wall and CPU time (gcc included), time by stage, C size."""
    from ..export import export_fmu_report
    from ..library import default_library

    n_cables, n_elm = size_of(case)
    library = default_library()
    with tempfile.TemporaryDirectory(prefix="cablerobots-build-bench-") as cache:
        os.environ["CABLEROBOTS_OBJECT_CACHE"] = cache  # cold: every generated object compiled
        out = Path(work) / case
        started, cpu = time.perf_counter(), _cpu_s()
        report = export_fmu_report(library, MODEL, out, backend="builtin",
                                   modifiers={"nCables": n_cables, "nElm": n_elm})
        wall, cpu = time.perf_counter() - started, _cpu_s() - cpu
    report.fmu.unlink(missing_ok=True)
    return {"wall_s": wall, "cpu_s": cpu, "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "n_cables": n_cables, "n_elm": n_elm, "states": report.n_states, "c_bytes": report.c_bytes,
            **{f"stage_{k.split(' ')[0]}_s": v for k, v in report.timings.items()}}


def fitted_exponent(times_by_size: dict[int, float]) -> float | None:
    """Slope of log(time) against log(nCables x nElm); None with fewer than two sizes."""
    sizes = sorted(times_by_size)
    if len(sizes) < 2:
        return None
    return float(np.polyfit(np.log(sizes), np.log([times_by_size[s] for s in sizes]), 1)[0])


def summary(rows: dict[str, dict]) -> dict:
    """``build_time_s_by_size`` (median wall s, keys ``"8x5"``), ``build_time_exponent`` (fitted
    on them), and the same for CPU time (gcc included), from the bench rows by case name."""
    done = {case: rows[case] for case in CASES if case in rows}
    walls = {case.removeprefix("build_"): float(row["median_wall_s"]) for case, row in done.items()}
    cpus = {case.removeprefix("build_"): float(row["median_cpu_s"]) for case, row in done.items()
            if row.get("median_cpu_s") is not None}

    def by_product(times: dict[str, float]) -> dict[int, float]:
        return {int(np.prod([int(n) for n in key.split("x")])): t for key, t in times.items()}

    return {"build_time_s_by_size": walls or None, "build_time_exponent": fitted_exponent(by_product(walls)),
            "build_cpu_s_by_size": cpus or None, "build_cpu_exponent": fitted_exponent(by_product(cpus))}

"""Parameter sweeps of the studies (``cablerobots sweep SPEC``), in local processes or on a Dask
cluster: docs/sweeps.md.

The modules, each one job:

- :mod:`.spec`: the TOML specification, read and checked;
- :mod:`.sampling`: the runs (grid, Latin hypercube, Monte Carlo);
- :mod:`.adapters`: the studies behind one interface (build once, run one sample, its metrics);
- :mod:`.workers`: where the runs execute (this process, local processes, Dask), the FMUs shipped;
- :mod:`.table`: runs.parquet / runs.csv, written run by run into the progress folder, resuming from it;
- :mod:`.analysis`: which parameter moves each metric (summary.json, figures);
- :mod:`.runner`: the whole sweep.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..library import FMUS_HELP, add_backend_argument


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _command(args: argparse.Namespace) -> int:
    from .runner import format_summary, run_sweep

    result = run_sweep(args.spec, args.out, args.workers, args.dask, args.fmus, args.backend,
                       progress=not args.quiet, retry_failed=args.retry_failed)
    print(format_summary(result.summary))
    print(f"wrote {Path(args.out) / 'runs.parquet'}, runs.csv, summary.json, "
          + ", ".join(result.summary["figures"]))
    return 0 if result.summary["failed"] == 0 else 1


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="a parameter sweep of a study (sag, hold, cablar, trajectory) from a TOML spec, "
                       "in local processes or on a Dask cluster; resumes after an interruption")
    p.add_argument("spec", help="the sweep specification (TOML; see docs/sweeps.md)")
    where = p.add_mutually_exclusive_group()  # a cluster's workers are its own
    where.add_argument("--workers", type=_positive_int, help="local worker processes (default: one per core; "
                       "1 runs in this process)")
    where.add_argument("--dask", metavar="ADDRESS", help="run on an existing Dask cluster: its scheduler's "
                       "address (tcp://HOST:8786); its workers need cablerobots[dask] installed")
    p.add_argument("--out", default="results/sweep", help="output folder (default results/sweep); a sweep "
                   "interrupted there resumes")
    p.add_argument("--retry-failed", action="store_true", help="on resuming, run the failed runs again")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--fmus", help=FMUS_HELP)
    add_backend_argument(p)
    p.set_defaults(func=_command)

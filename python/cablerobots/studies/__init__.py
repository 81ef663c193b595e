"""Registry of the study commands (sag, cablar, trajectory, workspace, robot, regress, bench, demo,
report) of the CLI."""

from __future__ import annotations

import argparse


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add every available study's sub-command to the parser."""
    from . import bench, cablar, demo, index_page, regress, robots, sag, trajectory, workspace

    sag.add_command(sub)
    cablar.add_command(sub)
    trajectory.add_command(sub)
    robots.add_command(sub)
    regress.add_command(sub)
    bench.add_command(sub)
    demo.add_command(sub)
    index_page.add_command(sub)
    workspace.add_command(sub)

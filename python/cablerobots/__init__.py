"""CableRobots: a Modelica/FMU workbench for cable-driven parallel robots.

The Modelica library lives in ``modelica/CableRobots``; this package exports it to FMUs
(:mod:`cablerobots.export`), simulates them with fmpy (:mod:`cablerobots.fmu`) and runs the
studies of Othman et al. 2018 (sag validation, the CABLAR trajectory).
"""

__version__ = "0.1.0"

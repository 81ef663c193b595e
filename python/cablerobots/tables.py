"""The tables of Othman et al. 2018 as package data, with small typed loaders.

The CSV files in ``cablerobots/data`` are plain transcriptions of the paper (provenance in
``data/README.md``); this module turns them into numpy arrays / a DataFrame / a dataclass in
SI units. Nothing here is adjusted: in particular :func:`trajectory_points` returns Table 4
as printed (x = 0, relative to the nominal plane), see :mod:`cablerobots.robot.geometry` for the
conversion to world coordinates.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from importlib import resources

import numpy as np
import pandas as pd

# The CSVs live in the data/ folder of the package (declared as package-data, not a
# subpackage), so they are reached from the package root.
_PACKAGE = "cablerobots"
_DATA_DIR = "data"

#: Files of the package data, by table.
PULLEYS_CSV = "table1_pulleys.csv"
PLATFORM_POINTS_CSV = "table2_platform_points.csv"
CABLE_PROPERTIES_CSV = "table3_cable_properties.csv"
TRAJECTORY_CSV = "table4_trajectory.csv"
SAG_CSV = "table6_sag.csv"

_XYZ_COLUMNS = ["x_m", "y_m", "z_m"]

# Unit strings as printed in Table 3, mapped to the factor that converts to SI.
_UNIT_TO_SI = {"GPa": 1e9, "kg/m3": 1.0, "m2": 1.0, "N.s/m": 1.0, "m": 1.0}


def _read_csv(name: str) -> pd.DataFrame:
    """Read one package-data CSV (works from a wheel or a source checkout)."""
    text = resources.files(_PACKAGE).joinpath(_DATA_DIR, name).read_text(encoding="utf-8")
    return pd.read_csv(io.StringIO(text))


def _xyz(name: str) -> np.ndarray:
    """The (n, 3) float array of the x_m, y_m, z_m columns of a package-data CSV."""
    frame = _read_csv(name)
    return frame[_XYZ_COLUMNS].to_numpy(dtype=float)


def pulley_points() -> np.ndarray:
    """Table 1: pulley fixed coordinates bB_i in the world frame O.

    Returns
    -------
    numpy.ndarray
        Shape (8, 3), metres, row i is cable i + 1.
    """
    return _xyz(PULLEYS_CSV)


def platform_points() -> np.ndarray:
    """Table 2: cable-to-platform connection points pP_i in the platform frame P.

    Returns
    -------
    numpy.ndarray
        Shape (8, 3), metres, row i is cable i + 1.
    """
    return _xyz(PLATFORM_POINTS_CSV)


def trajectory_points() -> np.ndarray:
    """Table 4: the 13 trajectory coordinates P_i, exactly as printed.

    The x column is 0 throughout; the paper's platform plane is the pulley plane x = 0.4 m,
    so world x = 0.4 + x_table (see :data:`cablerobots.robot.geometry.NOMINAL_PLANE_X_M`).

    Returns
    -------
    numpy.ndarray
        Shape (13, 3), metres, row i is P_{i+1}.
    """
    return _xyz(TRAJECTORY_CSV)


def sag_table() -> pd.DataFrame:
    """Table 6: cable sag versus cable length (experiment, the paper's simulation, error).

    Returns
    -------
    pandas.DataFrame
        Columns ``length_m``, ``experiment_mm``, ``paper_sim_mm``, ``paper_abs_error_mm``;
        9 rows, lengths 0.90 m to 3.00 m.
    """
    return _read_csv(SAG_CSV).astype(float)


@dataclass(frozen=True)
class CableProperties:
    """Table 3: properties of the 5 mm Dyneema cable, in SI units.

    Attributes
    ----------
    youngs_modulus_min_pa, youngs_modulus_max_pa
        Range of the modulus of elasticity E (109 to 132 GPa), Pa.
    density_min_kg_m3, density_max_kg_m3
        Range of the density rho (970 to 980 kg/m3).
    area_m2
        Cross-section area A (19.635e-6 m2, i.e. pi/4 * d**2 for d = 5 mm).
    damping_n_s_m
        Axial damping constant c (10 N.s/m, the paper's maximum).
    diameter_m
        Cable diameter d (0.005 m).
    """

    youngs_modulus_min_pa: float
    youngs_modulus_max_pa: float
    density_min_kg_m3: float
    density_max_kg_m3: float
    area_m2: float
    damping_n_s_m: float
    diameter_m: float

    @property
    def youngs_modulus_mid_pa(self) -> float:
        """Middle of the E range, Pa (120.5 GPa)."""
        return 0.5 * (self.youngs_modulus_min_pa + self.youngs_modulus_max_pa)

    @property
    def density_mid_kg_m3(self) -> float:
        """Middle of the density range, kg/m3 (975)."""
        return 0.5 * (self.density_min_kg_m3 + self.density_max_kg_m3)


def cable_properties() -> CableProperties:
    """Table 3 as a :class:`CableProperties` in SI units (GPa converted to Pa)."""
    frame = _read_csv(CABLE_PROPERTIES_CSV).set_index("property")
    scale = frame["unit"].map(_UNIT_TO_SI)
    if scale.isna().any():
        # A unit we cannot convert would silently become NaN; the data file is broken.
        unknown = sorted(set(frame["unit"][scale.isna()]))
        raise ValueError(f"{CABLE_PROPERTIES_CSV}: unknown unit(s) {unknown}")
    low = frame["min"].astype(float) * scale
    high = frame["max"].astype(float) * scale
    return CableProperties(
        youngs_modulus_min_pa=float(low["E"]),
        youngs_modulus_max_pa=float(high["E"]),
        density_min_kg_m3=float(low["rho"]),
        density_max_kg_m3=float(high["rho"]),
        area_m2=float(low["A"]),
        damping_n_s_m=float(low["damping"]),
        diameter_m=float(low["d"]),
    )

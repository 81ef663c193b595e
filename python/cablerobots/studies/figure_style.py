"""The look of every study figure: type sizes that read on a slide, a light grid."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

SLIDE_STYLE: dict[RcKeyType, Any] = {"font.size": 13, "axes.titlesize": 14, "axes.labelsize": 13, "xtick.labelsize": 12,
               "ytick.labelsize": 12, "legend.fontsize": 11, "lines.linewidth": 1.6, "axes.grid": True,
               "grid.alpha": 0.3, "figure.titlesize": 15}


@contextmanager
def slide_style() -> Iterator:
    """matplotlib.pyplot (Agg) with :data:`SLIDE_STYLE` for the figures made inside."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with plt.rc_context(SLIDE_STYLE):
        yield plt

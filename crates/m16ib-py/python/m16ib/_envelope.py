"""``m16ib.sweep``: the lift's envelope as a dict of numpy arrays (see ``_m16ib.sweep``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import _m16ib

if TYPE_CHECKING:  # pandas is optional: only to_pandas() needs it
    import pandas as _pandas


class SweepResult(dict):
    """The columns of a sweep (the CSV's of ``m16ib sweep``), each a numpy array in grid
    order: floats (NaN where a row has no figure), ``feasible`` bool, ``binding`` and
    ``reason`` str."""

    def to_pandas(self) -> _pandas.DataFrame:
        """The columns as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

        return pd.DataFrame({k: v for k, v in self.items()})

    @property
    def rows(self) -> int:
        """The number of grid points."""
        return len(self["mass"]) if "mass" in self else 0


def _columns(raw: dict) -> SweepResult:
    return SweepResult({k: np.asarray(v, dtype=str) if isinstance(v, list) else v for k, v in raw.items()})


def sweep(mass, height, time, **lift_options) -> SweepResult:
    """The lift's envelope over mass × height × time, as ``m16ib sweep``: `lift` at every
    grid point (time fastest, then height, then mass) on every core with the GIL released.

    Args:
        mass, height: a SPEC string (``"1,2,5"`` or ``"start:stop:step"``), a number or a
            sequence of numbers (kg, m).
        time: as mass (s), or ``"min"``: the shortest duration at each mass and height.
        **lift_options: dt, start, direction, orientation, q0, rates, robot, drives, limits,
            dwell, jobs (threads), rows=(start, stop) (a chunk of the grid), and the IK options.

    Returns:
        A :class:`SweepResult` (a dict of numpy arrays; ``to_pandas()``).
    """
    return _columns(_m16ib.sweep(mass, height, time, **lift_options))


def sweep_grid(mass, height, time):
    """The grid's axes as :func:`sweep` reads them: ``(mass, height, time)`` float arrays,
    ``time`` the string ``"min"`` for the shortest duration."""
    return _m16ib.sweep_grid(mass, height, time)

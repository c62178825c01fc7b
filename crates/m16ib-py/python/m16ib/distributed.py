"""``m16ib.distributed``: the same sweep as :func:`m16ib.sweep` on a Dask cluster.

The grid is split into chunks of consecutive grid points, one task per chunk calls
``m16ib.sweep(..., rows=(start, stop))`` on a worker, and the chunks are gathered back in
grid order: the result equals the local sweep's. Needs ``dask.distributed`` (the ``dask``
extra: ``pip install "./crates/m16ib-py[dask]"``) and the m16ib wheel on every worker.

>>> from dask.distributed import Client, LocalCluster          # doctest: +SKIP
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))  # doctest: +SKIP
>>> table = m16ib.distributed.sweep(client, mass="0:20:1", height="0.2,0.6", time="1:10:1")  # doctest: +SKIP
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from . import _m16ib
from ._envelope import SweepResult, sweep_grid
from ._envelope import sweep as _local_sweep

if TYPE_CHECKING:  # dask.distributed is optional: the `dask` extra
    from distributed import Client as _Client


def _opened(options: dict) -> dict:
    """The options with `robot` and `drives` given as paths opened here (on the worker)."""
    out = dict(options)
    robot, drives = out.get("robot"), out.get("drives")
    if isinstance(robot, (str, os.PathLike)):
        path = os.fspath(robot)
        out["robot"] = _m16ib.Robot.from_file(path) if path.lower().endswith(".json") else _m16ib.Robot.from_urdf(path)
    if isinstance(drives, (str, os.PathLike)):
        out["drives"] = _m16ib.Drives.from_json(drives)
    return out


def _chunk(mass, height, time, start: int, stop: int, options: dict) -> dict:
    """One task: the grid points start … stop − 1 on this worker."""
    return dict(_local_sweep(mass, height, time, rows=(start, stop), **_opened(options)))


def sweep(client: _Client, mass, height, time, chunks: int | None = None, **lift_options) -> SweepResult:
    """:func:`m16ib.sweep` on the Dask cluster of ``client`` (a ``dask.distributed.Client``).

    Args:
        client: the cluster's client (``Client(LocalCluster(...))``, ``Client("tcp://scheduler:8786")``).
        mass, height, time: as for :func:`m16ib.sweep`.
        chunks: how many tasks the grid is split into (at most one per grid point). Default:
            four per worker thread of the cluster.
        **lift_options: as for :func:`m16ib.sweep`; ``jobs`` (threads per task) defaults to 1,
            Dask's workers and threads giving the parallelism. ``robot`` and ``drives`` go to the
            workers as paths (a URDF or a DH robot file ``.json``; a drives file), which every
            worker opens; ``limits`` as a dict or a path.

    Returns:
        A :class:`m16ib.SweepResult`, equal to the local sweep's.
    """
    m, h, t = sweep_grid(mass, height, time)
    n = len(m) * len(h) * (1 if isinstance(t, str) else len(t))
    if chunks is None:
        threads = sum(client.nthreads().values()) or 1
        chunks = 4 * threads
    if isinstance(chunks, bool) or not isinstance(chunks, (int, np.integer)) or chunks < 1:
        raise ValueError(f"chunks: expected a whole number ≥ 1, got {chunks!r}")
    options = dict(lift_options)
    options.setdefault("jobs", 1)
    for name in ("robot", "drives"):
        if options.get(name) is not None and not isinstance(options[name], (str, os.PathLike)):
            raise TypeError(f"{name}: give m16ib.distributed.sweep a path (every worker opens it), not an object")
    chunks = max(1, min(int(chunks), n))
    bounds = [round(k * n / chunks) for k in range(chunks + 1)]
    # The axes travel as arrays (the time axis as "min"), so that every worker reads one grid.
    t_arg = t if isinstance(t, str) else list(t)
    futures = [
        client.submit(_chunk, list(m), list(h), t_arg, a, b, options, pure=False)
        for a, b in zip(bounds[:-1], bounds[1:], strict=False)
        if b > a
    ]
    parts = client.gather(futures)
    if not parts:
        return _local_sweep(list(m), list(h), t_arg, rows=(0, 0), **_opened(options))
    return SweepResult({k: np.concatenate([np.asarray(p[k]) for p in parts]) for k in parts[0]})

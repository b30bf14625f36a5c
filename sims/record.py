"""The run record: what a simulation writes, each file atomically.

A run directory holds

* ``trajectories.npz`` — arrays ``t`` (m,), ``x`` (m, n), ``diverged`` (bool),
  ``diverged_at`` (float, NaN when the run did not diverge),
  ``certificate_digest`` (str) and ``metadata`` (a JSON string);
* ``metrics.json`` — the metrics with sorted keys, finite numbers only, and
  ``certificate_digest``: the digest of the certificate the run validated;
* the figures, by the names the caller gives.

Each file is written to a temporary file in the same folder, flushed to
disk and renamed over the target, so a reader never sees a partial file.
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from sims.engine import Trajectory
from stability.files import atomic_write
from stability.errors import SpecError

__all__ = ["atomic_write", "json_ready", "write_run", "stderr_progress", "TRAJECTORY_FILE", "METRICS_FILE"]

TRAJECTORY_FILE = "trajectories.npz"
METRICS_FILE = "metrics.json"


def json_ready(value: Any, where: str = "metrics") -> Any:
    """A copy of ``value`` with NumPy scalars/arrays as plain Python, checked finite.

    Raises
    ------
    SpecError
        Naming the first non-finite number, non-string key or unsupported type.

    Examples
    --------
    >>> json_ready({"a": np.float64(1.5), "b": [np.int64(2), True, None]})
    {'a': 1.5, 'b': [2, True, None]}
    >>> json_ready({"rate": float("nan")})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: metrics.rate: expected a finite number, got nan
    """
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise SpecError(where, f"expected a finite number, got {value!r}")
        return float(value)
    if isinstance(value, Mapping):
        out = {}
        for key, item in value.items():
            if not isinstance(key, str):
                raise SpecError(where, f"expected string keys, got {key!r}")
            out[key] = json_ready(item, f"{where}.{key}")
        return out
    if isinstance(value, (list, tuple)):
        return [json_ready(item, f"{where}[{i}]") for i, item in enumerate(value)]
    raise SpecError(where, f"expected JSON data (number, string, bool, None, list, dict), got {type(value).__name__}")


def write_run(
    out_dir: str | os.PathLike,
    *,
    trajectory: Trajectory,
    metrics: Mapping[str, Any],
    certificate_digest: str,
    figures: Mapping[str, Callable[[Path], object]] | None = None,
) -> tuple[Path, ...]:
    """Write a run record into ``out_dir`` (created if needed); return the paths written.

    Parameters
    ----------
    out_dir : path
    trajectory : Trajectory
    metrics : Mapping
        JSON data; ``certificate_digest`` is added (a different value
        already there is an error).
    certificate_digest : str
        Digest of the certificate this run validated.
    figures : Mapping, optional
        File name → ``writer(path)`` drawing the figure at ``path`` (e.g.
        ``lambda p: plot_norm(trajectory, p, title="…")``); each is written
        atomically.

    Raises
    ------
    SpecError
        Non-finite metrics (naming the key), an empty digest, or a figure
        name that is not a plain file name.

    Examples
    --------
    >>> import tempfile
    >>> tr = Trajectory([0.0, 1.0], [[1.0], [0.5]])
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = write_run(folder, trajectory=tr, metrics={"final_norm": 0.5}, certificate_digest="sha256:00")
    ...     print([p.name for p in paths], json.loads(paths[1].read_text()))
    ['trajectories.npz', 'metrics.json'] {'certificate_digest': 'sha256:00', 'final_norm': 0.5}
    """
    if not isinstance(certificate_digest, str) or not certificate_digest:
        raise SpecError("certificate_digest", f"expected a non-empty string, got {certificate_digest!r}")
    clean = json_ready(dict(metrics))
    if clean.setdefault("certificate_digest", certificate_digest) != certificate_digest:
        raise SpecError("metrics.certificate_digest",
                        f"{clean['certificate_digest']!r} differs from certificate_digest {certificate_digest!r}")
    figures = dict(figures or {})
    for name in figures:
        if not isinstance(name, str) or Path(name).name != name or name in (TRAJECTORY_FILE, METRICS_FILE, "", "."):
            raise SpecError("figures", f"expected plain file names other than the record's own, got {name!r}")
    metadata = json.dumps(json_ready(dict(trajectory.metadata), "trajectory.metadata"), sort_keys=True)
    folder = Path(out_dir)

    def save_arrays(path: Path) -> None:
        with open(path, "wb") as stream:  # a file object: np.savez must not append its own suffix
            np.savez(
                stream, t=trajectory.t, x=trajectory.x, diverged=np.bool_(trajectory.diverged),
                diverged_at=np.float64(math.nan if trajectory.diverged_at is None else trajectory.diverged_at),
                certificate_digest=np.str_(certificate_digest), metadata=np.str_(metadata),
            )

    text = json.dumps(clean, sort_keys=True, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
    paths = [
        atomic_write(folder / TRAJECTORY_FILE, save_arrays),
        atomic_write(folder / METRICS_FILE, lambda path: path.write_text(text, encoding="utf-8")),
    ]
    paths.extend(atomic_write(folder / name, writer) for name, writer in figures.items())
    return tuple(paths)


def stderr_progress(enabled: bool) -> Callable[[str], None] | None:
    """A progress callback printing ``  … message`` on stderr when ``enabled``, else ``None``.

    Examples
    --------
    >>> stderr_progress(False) is None
    True
    """
    if not enabled:
        return None
    return lambda message: print(f"  … {message}", file=sys.stderr, flush=True)


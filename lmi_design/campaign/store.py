"""The results table, streamed: one CSV row per finished point, flushed and fsynced as it comes.

An interrupted campaign loses at most the row being written: on ``--resume`` a last line without
its newline is cut off, and every digest already in the table is skipped. The folder also holds
``campaign.json`` (the campaign's digest and columns, so that a resume into another campaign's
folder is refused) and ``certificates/<digest>.json``. ``results.parquet`` is written from the CSV
at the end when asked for (pyarrow needed).
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from stability.errors import SpecError
from stability.files import atomic_write

__all__ = ["ResultStore", "columns_for", "cell_text"]

_HEAD = ("point", "digest", "status", "reason")
_TAIL = ("certificate_digest", "certificate", "design_s", "verify_s", "simulate_s", "total_s", "worker", "values")


def columns_for(spec: Any) -> tuple[str, ...]:
    """The table's columns for campaign ``spec``.

    Examples
    --------
    >>> from lmi_design.campaign.spec import CampaignSpec
    >>> spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability",
    ...                                             "outputs": ["bounds.certified_delay[0]"]},
    ...                                "grid": [{"key": "system.h", "values": [1.0]}]})
    >>> columns_for(spec)[:8]
    ('point', 'digest', 'status', 'reason', 'system.h', 'draw', 'seed', 'draws')
    """
    return (*_HEAD, *(axis.key for axis in spec.grid), "draw", "seed", "draws", *spec.outputs,
            *(f"check.{c.name}" for c in spec.checks), *_TAIL)


def cell_text(value: Any) -> str:
    """The text a value takes in the table (``repr`` for floats, JSON for lists and tables)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value, sort_keys=True, separators=(",", ":"))
    return str(value)


class ResultStore:
    """``DIR/results.csv`` and its companions for one campaign.

    Parameters
    ----------
    folder : path
        The output folder (created if missing).
    columns : sequence of str
        :func:`columns_for` the campaign.
    campaign_digest : str
        Identifies the campaign; a folder holding another campaign's table is refused.
    resume : bool
        Continue an existing table (False: the folder must not hold one).
    """

    def __init__(self, folder: str | os.PathLike, columns: Sequence[str], campaign_digest: str, *,
                 resume: bool = False) -> None:
        self.folder = Path(folder)
        self.columns = tuple(columns)
        self.path = self.folder / "results.csv"
        self.certificates = self.folder / "certificates"
        meta_path = self.folder / "campaign.json"
        meta = {"campaign_digest": campaign_digest, "columns": list(self.columns)}
        self.done: dict[str, str] = {}
        if self.path.exists():
            self.check_folder(self.folder, resume=resume)
            stored = json.loads(meta_path.read_text(encoding="utf-8")) if meta_path.exists() else {}
            if stored.get("campaign_digest") != campaign_digest:
                raise SpecError("--resume", f"{str(self.folder)!r} holds another campaign's results "
                                            f"(digest {stored.get('campaign_digest')}, expected {campaign_digest})")
            self.done = self._recover()
        else:
            self.folder.mkdir(parents=True, exist_ok=True)
            atomic_write(meta_path, lambda tmp: tmp.write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8"))
            atomic_write(self.path, lambda tmp: tmp.write_text(self._line(self.columns), encoding="utf-8"))
        self.certificates.mkdir(exist_ok=True)
        self._handle = open(self.path, "a", encoding="utf-8", newline="")

    @staticmethod
    def check_folder(folder: str | os.PathLike, *, resume: bool) -> None:
        """Refuse, before anything is written, a folder holding a table when not resuming."""
        if (Path(folder) / "results.csv").exists() and not resume:
            raise SpecError("--out", f"{str(folder)!r} already holds results.csv; pass --resume to "
                                     "continue it, or choose another folder")

    @staticmethod
    def _line(cells: Iterable[str]) -> str:
        buffer = io.StringIO()
        csv.writer(buffer, lineterminator="\n").writerow(list(cells))
        return buffer.getvalue()

    def _recover(self) -> dict[str, str]:
        raw = self.path.read_bytes()
        if raw and not raw.endswith(b"\n"):
            # the row being written when the campaign was killed: cut it, its point runs again
            with open(self.path, "r+b") as handle:
                handle.truncate(raw.rfind(b"\n") + 1)
            raw = self.path.read_bytes()
        reader = csv.reader(io.StringIO(raw.decode("utf-8")))
        header = tuple(next(reader, ()))
        if header != self.columns:
            raise SpecError("--resume", f"results.csv has columns {list(header)[:6]}…, expected "
                                        f"{list(self.columns)[:6]}… (another campaign's table)")
        done: dict[str, str] = {}
        for row in reader:
            if len(row) == len(self.columns):
                done.setdefault(row[1], row[2])
        return done

    def append(self, row: Mapping[str, Any]) -> None:
        """Write one row (missing columns empty) and make it durable before returning."""
        unknown = set(row) - set(self.columns)
        if unknown:
            raise SpecError("row", f"unknown columns {sorted(unknown)}")
        self._handle.write(self._line(cell_text(row.get(c)) for c in self.columns))
        self._handle.flush()
        os.fsync(self._handle.fileno())
        self.done[str(row["digest"])] = str(row["status"])

    def close(self) -> None:
        """Close the table."""
        if not self._handle.closed:
            self._handle.close()

    def rows(self) -> list[dict[str, str]]:
        """Every row of the table (as text)."""
        return self.read_rows(self.folder)

    @staticmethod
    def read_rows(folder: str | os.PathLike) -> list[dict[str, str]]:
        """Every row of ``folder/results.csv`` (as text)."""
        with open(Path(folder) / "results.csv", encoding="utf-8", newline="") as handle:
            return list(csv.DictReader(handle))

    def write_parquet(self) -> Path:
        """``results.parquet`` from the CSV (atomically). Raises SpecError without pyarrow."""
        try:
            import pyarrow.csv as pa_csv
            import pyarrow.parquet as pq
        except ImportError as exc:
            raise SpecError("--format", "parquet needs pyarrow (pip install pyarrow); got it missing") from exc
        table = pa_csv.read_csv(self.path)
        return atomic_write(self.folder / "results.parquet", lambda tmp: pq.write_table(table, tmp))

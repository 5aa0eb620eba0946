"""Finished designs kept on disk, so an interrupted study resumes.

See docs/studies.md#resuming.

The output folder holds ``study.json`` (the study's settings and
fingerprint) and ``designs/part-FIRST-LAST.json``, one file per finished
task, each written whole through :mod:`hyperarm._io` (a study stopped at
any moment leaves complete files only). A run in a folder that holds the
same study skips the designs already there; a folder that holds another
study is refused unless the run starts over (``restart``).
"""

from __future__ import annotations

import json
import pathlib
from typing import Any

from .._io import write_text_atomic
from ..errors import ConfigError, OutputError

__all__ = ["Store", "STUDY_FILE", "PARTS"]

STUDY_FILE = "study.json"
PARTS = "designs"


class Store:
    """The finished designs of one study in ``folder`` (made by
    :func:`hyperarm._io.open_folder`)."""

    def __init__(
        self, folder: pathlib.Path, fingerprint: str, about: dict[str, Any], restart=False
    ):
        self.folder = pathlib.Path(folder)
        self.parts = self.folder / PARTS
        self.fingerprint = fingerprint
        meta = self.folder / STUDY_FILE
        if meta.exists():
            try:
                old = json.loads(meta.read_text(encoding="utf-8")).get("fingerprint")
            except (OSError, ValueError, AttributeError) as e:
                raise ConfigError(f"{meta}: not a study file written by hyperarm ({e})") from e
            if old != fingerprint and not restart:
                raise OutputError(
                    f"output folder {folder} holds another study (fingerprint {old}, this "
                    f"one {fingerprint}); use another folder, or --restart to replace it"
                )
        if restart:
            self.clear()
        try:
            self.parts.mkdir(exist_ok=True)
        except OSError as e:
            raise OutputError(f"cannot create {self.parts}: {e.strerror or e}") from e
        body = {"fingerprint": fingerprint, **about}
        write_text_atomic(meta, json.dumps(body, indent=2, sort_keys=True) + "\n")

    def clear(self) -> None:
        """Removes the finished designs of an earlier study."""
        if self.parts.is_dir():
            for p in self.parts.glob("part-*.json"):
                p.unlink()

    def load(self) -> dict[int, dict[str, Any]]:
        """The finished rows by design index (each design once)."""
        rows: dict[int, dict[str, Any]] = {}
        if not self.parts.is_dir():
            return rows
        for p in sorted(self.parts.glob("part-*.json")):
            try:
                body = json.loads(p.read_text(encoding="utf-8"))
            except (OSError, ValueError) as e:
                raise ConfigError(f"{p}: unreadable finished designs ({e}); delete it") from e
            if body.get("fingerprint") != self.fingerprint:
                continue
            for row in body["rows"]:
                rows.setdefault(int(row["design"]), row)
        return rows

    def add(self, rows: list[dict[str, Any]]) -> None:
        """Keeps the rows of one finished task."""
        first, last = rows[0]["design"], rows[-1]["design"]
        body = {"fingerprint": self.fingerprint, "rows": rows}
        write_text_atomic(
            self.parts / f"part-{first:08d}-{last:08d}.json",
            json.dumps(body, allow_nan=True, separators=(",", ":")) + "\n",
        )

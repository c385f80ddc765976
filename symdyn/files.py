"""Writing a folder of files all or nothing (generated code, cache entries, results).

Examples
--------
>>> import tempfile
>>> from pathlib import Path
>>> root = Path(tempfile.mkdtemp())
>>> staging = stage_files(root / "out", {"a.txt": "x\\n", "b.bin": b"\\0"})
>>> replace_directory(staging, root / "out")
>>> sorted(p.name for p in (root / "out").iterdir())
['a.txt', 'b.bin']
"""

from __future__ import annotations

import os
import shutil
import tempfile
import uuid
from pathlib import Path
from typing import Mapping

__all__ = ["stage_files", "replace_directory"]


def stage_files(target: Path, files: Mapping[str, str | bytes], suffix: str = "") -> Path:
    """Write *files* into a new hidden folder beside *target*, and return that folder.

    Text is written as UTF-8 with ``\\n`` line ends (the same bytes on every
    machine), bytes as they are. On any error the folder is removed again.
    """
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=suffix, dir=target.parent))
    try:
        for name in sorted(files):
            content = files[name]
            if isinstance(content, bytes):
                (staging / name).write_bytes(content)
            else:
                with open(staging / name, "w", encoding="utf-8", newline="\n") as handle:
                    handle.write(content)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return staging


def replace_directory(staging: Path, target: Path) -> None:
    """Put the folder *staging* in the place of *target* (which may exist), by renames.

    An existing *target* is moved aside first and put back if the second rename
    fails, so *target* is always either the old folder or the new one.
    """
    if not target.exists():
        os.rename(staging, target)
        return
    old = target.parent / f".{target.name}.{uuid.uuid4().hex}.old"
    os.rename(target, old)
    try:
        os.rename(staging, target)
    except BaseException:
        os.rename(old, target)
        raise
    shutil.rmtree(old, ignore_errors=True)

"""File names the tool derives from a scenario's own names, and content hashes.

A scenario names itself freely (MATSim's equil network is ``equil test network``),
but SUMO splits every list value of a ``.sumocfg`` and of its command line at
spaces and commas, and shells split at much more.  So a file name derived from a
scenario's name keeps only ASCII letters, digits, ``_``, ``-`` and ``.``; the name
itself stays inside the files as a label (:func:`label`).
"""
from __future__ import annotations

import hashlib
import os
import re
import unicodedata
from pathlib import Path

from dedp_sumo.errors import one_line

#: longest stem kept whole; a longer one keeps its start and a hash of the whole name
MAX_STEM = 64
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def safe_stem(name: object, default: str = "scenario") -> str:
    """``name`` as a file name stem that SUMO, shells and file systems take as one
    word: accents dropped (``Zürich`` -> ``Zurich``), every run of other characters
    one ``_``, no leading ``.`` or ``-`` (a hidden file, an option), at most
    :data:`MAX_STEM` characters; ``default`` where nothing is left."""
    text = str(name or "")
    s = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii")
    s = _UNSAFE.sub("_", s).strip("._-")
    if len(s) > MAX_STEM:
        # distinct long names must not meet in one stem
        s = s[: MAX_STEM - 9].rstrip("._-") + "_" + hashlib.sha256(text.encode("utf-8")).hexdigest()[:8]
    return s or default


def label(name: object) -> str:
    """``name`` as one line fit for an XML comment (no ``--``, control characters escaped)."""
    return re.sub("-{2,}", "-", one_line(str(name)))


def sha256_file(path: str | os.PathLike) -> str:
    """Hex sha256 of a file's bytes, read in blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def relative_to(path: str | os.PathLike, folder: str | os.PathLike) -> str:
    """``path`` relative to ``folder`` (both resolved), POSIX-style; absolute where
    no relative path exists (another drive)."""
    p, f = Path(path).resolve(), Path(folder).resolve()
    try:
        return Path(os.path.relpath(p, f)).as_posix()
    except ValueError:
        return str(p)


def find_path(p: str, *bases: Path, cwd_first: bool = True) -> Path | None:
    """``p`` as given (absolute, or relative to the working directory), else relative
    to each of ``bases``: older run.json and model files store paths as the user typed
    them.  ``cwd_first=False`` tries the working directory last."""
    path = Path(p)
    if path.is_absolute():
        return path if path.exists() else None
    cands = [b / path for b in bases]
    cands.insert(0 if cwd_first else len(cands), Path.cwd() / path)
    for cand in cands:
        if cand.exists():
            return cand.resolve()
    return None

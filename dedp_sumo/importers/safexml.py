"""Safe, streaming XML reading for every importer.

Untrusted scenario files must never expand entities, resolve external entities or
fetch DTDs (MATSim files carry DOCTYPEs with http URLs).  defusedxml refuses all of
that; we translate its and expat's failures into one-line :class:`XMLFormatError`s
that name the file and line.
"""
from __future__ import annotations

import gzip
import io
import os
import zlib
from pathlib import Path
from typing import IO, Iterator
from xml.etree.ElementTree import Element, ParseError

from defusedxml import DefusedXmlException
from defusedxml.ElementTree import iterparse

from dedp_sumo.errors import XMLFormatError

_FIX = "fix or regenerate the file"


def open_maybe_gzip(path: str | os.PathLike) -> IO[bytes]:
    """Open ``path`` for binary reading, transparently gunzipping ``.gz`` or gzip magic."""
    p = Path(path)
    if not p.is_file():
        raise XMLFormatError(f"{p}: file not found; check the path")
    fh = open(p, "rb")
    magic = fh.read(2)
    fh.seek(0)
    if magic == b"\x1f\x8b":
        return gzip.GzipFile(fileobj=fh, mode="rb")  # type: ignore[return-value]
    if p.suffix == ".gz":
        fh.close()
        raise XMLFormatError(f"{p}: not a gzip file (bad magic bytes); recompress it with gzip or drop the .gz suffix")
    return fh


def iter_elements(path: str | os.PathLike, tags: set[str] | None = None) -> Iterator[tuple[str, Element]]:
    """Yield ``(event, element)`` pairs ("start"/"end") streaming through ``path``.

    Elements are yielded on "end" with their children; callers clear them when done.
    When ``tags`` is given only those tags are yielded at "end" (starts are always
    yielded, so callers can track the enclosing element).
    """
    p = Path(path)
    fh = open_maybe_gzip(p)
    try:
        it = iterparse(fh, events=("start", "end"), forbid_dtd=False, forbid_entities=True, forbid_external=True)
        while True:
            try:
                ev, el = next(it)
            except StopIteration:
                break
            except ParseError as e:
                line = getattr(e, "position", (None,))[0]
                raise XMLFormatError(f"{p}:{line}: malformed XML ({e.msg if hasattr(e, 'msg') else e}); {_FIX}") from None
            except DefusedXmlException as e:
                raise XMLFormatError(
                    f"{p}: refused hostile XML ({type(e).__name__}: entity declarations and external references are never processed); remove the DTD internal subset/entities"
                ) from None
            except (EOFError, zlib.error, gzip.BadGzipFile, OSError) as e:
                raise XMLFormatError(f"{p}: corrupt or truncated gzip ({e}); recompress the file") from None
            if ev == "end" and tags is not None and el.tag not in tags:
                continue
            yield ev, el
    finally:
        fh.close()


def root_tag(path: str | os.PathLike) -> str:
    """The tag of the document element (used to detect the file format)."""
    for ev, el in iter_elements(path):
        if ev == "start":
            return el.tag
    raise XMLFormatError(f"{path}: empty XML document; {_FIX}")


def parse_bytes_safely(data: bytes, name: str = "<bytes>") -> Element:
    """Parse a whole small document held in memory (used for embedded snippets)."""
    root = None
    tmp = io.BytesIO(data)
    try:
        for ev, el in iterparse(tmp, events=("end",), forbid_dtd=False, forbid_entities=True, forbid_external=True):
            root = el
    except ParseError as e:
        raise XMLFormatError(f"{name}: malformed XML ({e}); {_FIX}") from None
    except DefusedXmlException as e:
        raise XMLFormatError(f"{name}: refused hostile XML ({type(e).__name__}); remove entities") from None
    if root is None:
        raise XMLFormatError(f"{name}: empty XML document; {_FIX}")
    return root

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

#: longest stretch without a "<" (one text node, tag or attribute value) that
#: expat must hold whole; nothing in a scenario file comes near it, a gzip bomb of
#: blanks (1 GB in 1 MB) does
MAX_TOKEN_BYTES = 64 * 2**20
#: deepest element nesting (scenario files nest 6 deep); every open element stays
#: in memory until it closes
MAX_DEPTH = 1000


class _Guarded:
    """A file object that refuses one XML token (text, tag) over MAX_TOKEN_BYTES."""

    def __init__(self, fh: IO[bytes], path: Path):
        self.fh, self.path, self.run = fh, path, 0

    def read(self, n: int = -1) -> bytes:
        data = self.fh.read(n)
        i = data.rfind(b"<")
        self.run = self.run + len(data) if i < 0 else len(data) - i - 1
        if self.run > MAX_TOKEN_BYTES:
            raise XMLFormatError(f"{self.path}: more than {MAX_TOKEN_BYTES >> 20} MiB without markup (one text, tag or "
                                 f"attribute that long); {_FIX}")
        return data


def is_file(path: str | os.PathLike) -> bool:
    """``Path.is_file`` that says False, not OSError, for names the OS refuses
    (too long, embedded NUL): such names come from hostile configuration files."""
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def open_maybe_gzip(path: str | os.PathLike) -> IO[bytes]:
    """Open ``path`` for binary reading, transparently gunzipping ``.gz`` or gzip magic."""
    p = Path(path)
    if not is_file(p):
        raise XMLFormatError(f"{p}: file not found; check the path")
    try:
        fh = open(p, "rb")
        magic = fh.read(2)
        fh.seek(0)
    except OSError as e:
        raise XMLFormatError(f"{p}: cannot read the file ({e.strerror}); check its permissions") from None
    if magic == b"\x1f\x8b":
        gz = gzip.GzipFile(fileobj=fh, mode="rb")
        gz.myfileobj = fh  # closing the gzip stream closes the file too
        return gz  # type: ignore[return-value]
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
    depth = 0
    try:
        it = iterparse(_Guarded(fh, p), events=("start", "end"), forbid_dtd=False, forbid_entities=True, forbid_external=True)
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
            except (LookupError, ValueError) as e:  # e.g. encoding="NaN" or a multi-byte encoding expat lacks
                raise XMLFormatError(f"{p}: unreadable XML declaration or encoding ({e}); save the file as UTF-8") from None
            if ev == "start":
                depth += 1
                if depth > MAX_DEPTH:
                    raise XMLFormatError(f"{p} <{el.tag}>: elements nested more than {MAX_DEPTH} deep; {_FIX}")
            else:
                depth -= 1
                if tags is not None and el.tag not in tags:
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

"""The versioned model file: gzip-compressed JSON with an exact round trip.

Layout: ``{"format": "dedp-sumo-model", "version": N, "model": {...}}``.  Floats
are written with Python's shortest repr (exact round trip); infinity is written as
the string "inf" so the file stays standard JSON.
"""
from __future__ import annotations

import dataclasses
import functools
import gzip
import itertools
import json
import math
import os
import typing
import zlib
from pathlib import Path
from typing import Any, Iterator, get_args, get_origin, get_type_hints

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ModelFormatError
from dedp_sumo.model import core

FORMAT = "dedp-sumo-model"
VERSION = 1


@functools.cache
def _field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls))


_PLAIN = (int, str, bool, type(None))


def to_jsonable(obj: Any) -> Any:
    t = type(obj)  # exact-type fast paths: a million-agent model calls this ~40 million times
    if t in _PLAIN:
        return obj
    if t is float:
        return obj if not math.isinf(obj) else ("inf" if obj > 0 else "-inf")
    if t is tuple or t is list:
        return [to_jsonable(x) for x in obj]
    if dataclasses.is_dataclass(obj):
        return {name: to_jsonable(getattr(obj, name)) for name in _field_names(type(obj))}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(x) for x in obj]
    if isinstance(obj, float) and math.isinf(obj):
        return "inf" if obj > 0 else "-inf"
    return obj


def from_jsonable(tp: Any, data: Any) -> Any:
    origin = get_origin(tp)
    if dataclasses.is_dataclass(tp):
        hints = get_type_hints(tp, vars(core))
        kwargs = {}
        for f in dataclasses.fields(tp):
            if f.name in data:
                kwargs[f.name] = from_jsonable(hints[f.name], data[f.name])
        return tp(**kwargs)
    if origin is tuple:
        args = get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(from_jsonable(args[0], x) for x in data)
        return tuple(from_jsonable(a, x) for a, x in zip(args, data))
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        if data is None:
            return None
        args = [a for a in get_args(tp) if a is not type(None)]
        return from_jsonable(args[0], data)
    if tp is float:
        if data in ("inf", "-inf"):
            return math.inf if data == "inf" else -math.inf
        return float(data)
    if tp is int:
        return int(data)
    return data


def write_document(path: str | os.PathLike, fmt: str, version: int, payload: dict) -> None:
    """Write any dedp-sumo document atomically (gzip if the name ends with .gz)."""
    doc = {"format": fmt, "version": version, **payload}
    text = json.dumps(doc, separators=(",", ":"), allow_nan=False)
    p = Path(path)
    if p.suffix == ".gz":
        with atomic_write(p, "wb") as fh:
            fh.write(gzip.compress(text.encode(), mtime=0))
    else:
        with atomic_write(p, "w") as fh:
            fh.write(text)


def _json_chunks(obj: Any) -> Iterator[str]:
    """The text ``json.dumps(to_jsonable(obj), separators=(",", ":"), allow_nan=False)``
    in pieces: a dataclass field by field, a long tuple element by element, so that
    no JSON tree or string of a whole model (a million agents) is ever held."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        sep = "{"
        for name in _field_names(type(obj)):
            yield sep + json.dumps(name) + ":"
            sep = ","
            yield from _json_chunks(getattr(obj, name))
        yield "{}" if sep == "{" else "}"
    elif isinstance(obj, (list, tuple)) and len(obj) > 64:
        sep = "["
        for x in obj:
            yield sep
            sep = ","
            yield _dumps(x)
        yield "]"
    else:
        yield _dumps(obj)


def _dumps(obj: Any) -> str:
    return json.dumps(to_jsonable(obj), separators=(",", ":"), allow_nan=False)


def write_document_streaming(path: str | os.PathLike, fmt: str, version: int, payload: dict) -> None:
    """:func:`write_document` for big documents: the same file, written piece by piece."""
    p = Path(path)
    # zlib's own gzip framing (wbits 31, mtime 0) is what gzip.compress(mtime=0) writes
    z = zlib.compressobj(9, zlib.DEFLATED, 31) if p.suffix == ".gz" else None
    with atomic_write(p, "wb") as fh:

        def emit(text: str) -> None:
            data = text.encode()
            fh.write(z.compress(data) if z is not None else data)

        buf: list[str] = []
        size = 0
        head = json.dumps({"format": fmt, "version": version}, separators=(",", ":"))[:-1]
        for key, value in payload.items():
            for piece in itertools.chain((head + "," + json.dumps(key) + ":",), _json_chunks(value)):
                buf.append(piece)
                size += len(piece)
                if size > 1 << 20:
                    emit("".join(buf))
                    buf, size = [], 0
            head = ""
        buf.append("}")
        emit("".join(buf))
        if z is not None:
            fh.write(z.flush())


def read_document(path: str | os.PathLike, fmt: str, version: int) -> dict:
    p = Path(path)
    if not p.is_file():
        raise ModelFormatError(f"{p}: file not found; check the path")
    try:
        raw = p.read_bytes()
        if raw[:2] == b"\x1f\x8b":
            raw = gzip.decompress(raw)
        doc = json.loads(raw)
    except (OSError, EOFError, zlib.error, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ModelFormatError(f"{p}: not a readable {fmt} file ({e}); regenerate it") from None
    if not isinstance(doc, dict) or doc.get("format") != fmt:
        raise ModelFormatError(f"{p}: not a {fmt} file (format is {doc.get('format') if isinstance(doc, dict) else None!r}); pass a file written by dedp-sumo")
    if doc.get("version") != version:
        raise ModelFormatError(
            f"{p}: {fmt} format version {doc.get('version')} is not supported (this dedp-sumo reads version {version}); regenerate it with this version"
        )
    return doc


def save_model(model: core.Model, path: str | os.PathLike) -> None:
    write_document_streaming(path, FORMAT, VERSION, {"summary": model.summary(), "model": model})


def load_model(path: str | os.PathLike) -> core.Model:
    doc = read_document(path, FORMAT, VERSION)
    try:
        return from_jsonable(core.Model, doc["model"])
    except (KeyError, TypeError, ValueError) as e:
        raise ModelFormatError(f"{path}: model content is damaged ({e}); regenerate it with import-network") from None

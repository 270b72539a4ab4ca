"""The versioned model file: gzip-compressed JSON with an exact round trip.

Layout: ``{"format": "dedp-sumo-model", "version": N, "model": {...}}``.  Floats
are written with Python's shortest repr (exact round trip); infinity is written as
the string "inf" so the file stays standard JSON.
"""
from __future__ import annotations

import dataclasses
import gzip
import json
import math
import os
import typing
import zlib
from pathlib import Path
from typing import Any, get_args, get_origin, get_type_hints

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ModelFormatError
from dedp_sumo.model import core

FORMAT = "dedp-sumo-model"
VERSION = 1


def to_jsonable(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj):
        return {f.name: to_jsonable(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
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
    write_document(path, FORMAT, VERSION, {"summary": model.summary(), "model": to_jsonable(model)})


def load_model(path: str | os.PathLike) -> core.Model:
    doc = read_document(path, FORMAT, VERSION)
    try:
        return from_jsonable(core.Model, doc["model"])
    except (KeyError, TypeError, ValueError) as e:
        raise ModelFormatError(f"{path}: model content is damaged ({e}); regenerate it with import-network") from None

"""Files of tensors and plain data: the only kind a RUN_DIR's torch files may be.

A policy or checkpoint someone sends you is read with ``torch.load(weights_only=True)``,
which rebuilds tensors, numbers, strings, lists, tuples and dicts and refuses any
other object, so a crafted pickle cannot run code.  What is saved is first reduced
to those types (:func:`plain`): numpy arrays become tensors.
"""
from __future__ import annotations

import os
import pickle
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import torch

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ModelFormatError


def plain(obj: Any) -> Any:
    """``obj`` with numpy arrays as tensors and numpy scalars as Python numbers, so
    that a weights-only load rebuilds it."""
    if isinstance(obj, np.ndarray):
        return torch.from_numpy(np.ascontiguousarray(obj))
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, torch.Tensor):
        return obj.detach().cpu()
    if isinstance(obj, dict):
        return {k: plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(plain(v) for v in obj)
    return obj


def save(path: str | os.PathLike, doc: Any) -> None:
    with atomic_write(path, "wb") as fh:
        torch.save(plain(doc), fh)


def load(path: str | os.PathLike, *, what: str, fix: str) -> Any:
    """The document in ``path``, rebuilt from tensors and plain data only.

    ``what`` names the file's kind in messages ("policy file"), ``fix`` what the
    user should do when it is unreadable."""
    p = Path(path)
    try:
        with warnings.catch_warnings():
            # torch warns about a foreign file's pickle protocol before refusing it: the
            # refusal below is the one line the user gets
            warnings.simplefilter("ignore", UserWarning)
            return torch.load(p, map_location="cpu", weights_only=True)
    except FileNotFoundError:
        raise ModelFormatError(f"{p}: file not found; {fix}") from None
    except pickle.UnpicklingError:
        # torch's message quotes the refused global; the user needs only the verdict
        raise ModelFormatError(f"{p}: refused, the {what} holds objects other than tensors and plain data "
                               f"(loading it could run code); use only files dedp-sumo wrote, or {fix}") from None
    except Exception as e:  # torch raises many types for damaged files
        raise ModelFormatError(f"{p}: not a readable {what} ({type(e).__name__}); {fix}") from None

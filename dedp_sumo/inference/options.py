"""The engine's settings: one value object, recorded in ``run.json`` (``engine``).

Each field has an environment variable that overrides its default for every engine
the process builds (:meth:`EngineOptions.from_env`), read when an engine is built,
not at import.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from typing import Mapping

from dedp_sumo.errors import ConfigError

_ENV = {"compile": "DEDP_COMPILE", "compile_work": "DEDP_COMPILE_WORK", "fit_buckets": "DEDP_FIT_BUCKETS",
        "activation_budget": "DEDP_ACTIVATION_BUDGET", "keep_graph_work": "DEDP_KEEP_GRAPH_WORK",
        "engine": "DEDP_ENGINE", "kernels": "DEDP_FUSED_KERNELS"}
#: the implementations of a pass (EngineOptions.engine)
ENGINES = ("torch", "fused")
#: the fused engine's kernels (EngineOptions.kernels)
KERNELS = ("auto", "native", "numba")
#: the variable that chooses the engine
ENGINE_ENV = _ENV["engine"]
_FALSE = ("0", "false", "no")


@dataclass(frozen=True)
class EngineOptions:
    #: compile the step core with torch.compile; None decides by the model's work
    compile: bool | None = None
    #: kernel entries x steps above which the step core is compiled (with compile None)
    compile_work: float = 5e6
    #: support buckets fitted to the locations' bounds (else the fixed ladder)
    fit_buckets: bool = True
    #: share of a step's activations the compiled backward may save instead of recomputing
    activation_budget: float = 0.0
    #: below this many kernel entries per pass the whole autograd graph is kept (no
    #: checkpoint recompute; the saved tensors cost about 16 bytes per entry)
    keep_graph_work: float = 2e7
    #: "fused": a mean-field pass of a schedule policy on the CPU runs as one numba call
    #: (inference/fused.py), every other pass (EP tilts, nn policies, CUDA) on torch;
    #: "torch": every pass on torch (the reference)
    engine: str = "fused"
    #: the fused engine's kernels: "native" (C++, built at install), "numba" (compiled
    #: at the first pass, cached), "auto": native where it was built, else numba
    kernels: str = "auto"

    def __post_init__(self):
        if self.engine not in ENGINES:
            raise ConfigError(f"engine {self.engine!r}: choose one of {', '.join(ENGINES)}")
        if self.kernels not in KERNELS:
            raise ConfigError(f"kernels {self.kernels!r}: choose one of {', '.join(KERNELS)}")

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None) -> "EngineOptions":
        env = os.environ if env is None else env
        values = {}
        for f in fields(cls):
            raw = env.get(_ENV[f.name])
            if raw is None or raw.strip() == "":
                continue
            if f.name in ("engine", "kernels"):
                values[f.name] = raw.strip().lower()
                choices = ENGINES if f.name == "engine" else KERNELS
                if values[f.name] not in choices:
                    raise ConfigError(f"{_ENV[f.name]}={raw}: choose one of {', '.join(choices)}")
                continue
            if f.name in ("compile", "fit_buckets"):
                values[f.name] = raw.strip().lower() not in _FALSE
                continue
            try:
                x = float(raw)
            except ValueError:
                x = math.nan
            if not (math.isfinite(x) and x >= 0):
                raise ConfigError(f"{_ENV[f.name]}={raw}: not a non-negative number; fix or unset the variable")
            values[f.name] = x
        return cls(**values)

"""Clock times as SUMO, MATSim and the command line write them, in seconds."""
from __future__ import annotations

import math


def seconds(text: str) -> float:
    """Seconds from plain seconds, ``H:MM``, ``HH:MM:SS`` or ``D:HH:MM:SS`` (fields may be
    fractional, a leading ``-`` negates the whole); ``ValueError`` on anything else,
    which each caller turns into its own one-line error."""
    s = text.strip()
    if ":" in s:
        parts = [float(x) for x in s.lstrip("-").split(":")]
        if len(parts) not in (2, 3, 4):
            raise ValueError(text)
        parts = [0.0] * (4 - len(parts)) + parts if len(parts) == 4 else [0.0] + parts + [0.0] * (3 - len(parts))
        v = (-1.0 if s.startswith("-") else 1.0) * (parts[0] * 86400 + parts[1] * 3600 + parts[2] * 60 + parts[3])
    else:
        v = float(s)
    if not math.isfinite(v):
        raise ValueError(text)
    return v

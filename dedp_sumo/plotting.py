"""Headless matplotlib and atomic PNG writes, shared by every command that plots."""
from __future__ import annotations

import io
from pathlib import Path

from dedp_sumo.atomic import atomic_write


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend, imported only when a plot is drawn
    (no display needed, and the CLI starts without matplotlib)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_png(fig, path: Path, *, tight: bool = True) -> None:
    """Render to memory first, so that a failed render leaves no partial file."""
    plt = pyplot()
    if tight:
        fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    with atomic_write(path, "wb") as fh:
        fh.write(buf.getvalue())

"""What every benchmark in tools/ records about where it ran."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def commit() -> str:
    """HEAD, with "-dirty" when tracked files have uncommitted changes; "unknown" outside git."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT, capture_output=True,
                               text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def cpu_name() -> str:
    import platform

    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def run_cli(args: list[str], log: Path) -> float:
    """Run ``python -m dedp_sumo ARGS`` from the repository root, its output into
    ``log``; returns the wall time."""
    t0 = time.time()
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    with open(log, "w") as fh:
        subprocess.run([sys.executable, "-m", "dedp_sumo", *args], cwd=ROOT, env=env, check=True, stdout=fh,
                       stderr=subprocess.STDOUT)
    return round(time.time() - t0, 1)


def write_result(out: Path, doc: dict) -> None:
    """``doc`` with the machine and the commit, written atomically to ``out`` as JSON."""
    import json
    import platform

    sys.path.insert(0, str(ROOT))
    from dedp_sumo.atomic import atomic_write

    doc = {**doc, "machine": {"cpu": cpu_name(), "cores": os.cpu_count(), "python": platform.python_version()},
           "commit": commit()}
    with atomic_write(out) as fh:
        fh.write(json.dumps(doc, indent=1) + "\n")

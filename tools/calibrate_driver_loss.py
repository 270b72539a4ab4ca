#!/usr/bin/env python3
"""Measure in SUMO the time a car loses with the road to itself: the driver loss.

    python tools/calibrate_driver_loss.py --out benchmarks/driver_loss.json [--speeds 8.33,13.89,19.44,27.78,36.11]
        [--length 5000] [--seeds 2] [--vehicles 100]

SUMO's default car (Krauss, ``sigma`` 0.5) dawdles: even alone on a straight road it
drives below its desired speed, and SUMO's ``timeLoss`` counts that.  Per lane speed v,
one straight single-lane road of ``--length`` m, with cars inserted two minutes apart
(so that none meets another); the loss share is ``sum(timeLoss) / sum(ideal time)``
over the cars, the ideal time being the road's length at the car's desired speed
(the lane speed times its ``speedFactor``).  ``dedp_sumo/model/delay.py``'s
``DRIVER_LOSS`` holds these shares, and ``tests/test_model_delay.py`` checks one
against a short run of SUMO.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
for p in (ROOT, ROOT / "tools"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))
from benchinfo import write_result  # noqa: E402
from make_grid import sumo_binary  # noqa: E402

HEADWAY_S = 120.0  # cars this far apart never meet


def road(work: Path, speed: float, length: float) -> Path:
    """A straight single-lane road of ``length`` m (and 100 m beyond, where cars leave)."""
    nod, edg, net = work / "road.nod.xml", work / "road.edg.xml", work / "road.net.xml"
    nod.write_text(f'<nodes><node id="a" x="0" y="0"/><node id="b" x="{length:g}" y="0"/>'
                   f'<node id="c" x="{length + 100:g}" y="0"/></nodes>\n')
    edg.write_text(f'<edges><edge id="ab" from="a" to="b" numLanes="1" speed="{speed:g}"/>'
                   f'<edge id="bc" from="b" to="c" numLanes="1" speed="{speed:g}"/></edges>\n')
    subprocess.run([sumo_binary("netconvert"), "--node-files", str(nod), "--edge-files", str(edg), "-o", str(net),
                    "--no-warnings", "true"], check=True, capture_output=True)
    return net


def loss_share(speed: float, length: float = 5000.0, seeds: int = 2, vehicles: int = 100) -> dict:
    """SUMO's timeLoss over the ideal time of lone cars at lane speed ``speed``."""
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        net = road(work, speed, length)
        rou = work / "cars.rou.xml"
        rou.write_text(f'<routes><flow id="f" begin="0" end="{vehicles * HEADWAY_S:g}" period="{HEADWAY_S:g}" '
                       f'from="ab" to="bc"/></routes>\n')
        lost = ideal = 0.0
        n = 0
        for seed in range(1, seeds + 1):
            out = work / f"trips{seed}.xml"
            subprocess.run([sumo_binary("sumo"), "-n", str(net), "-r", str(rou), "--tripinfo-output", str(out),
                            "--no-step-log", "true", "--no-warnings", "true", "--seed", str(seed)],
                           check=True, capture_output=True)
            for t in ET.parse(out).getroot().iter("tripinfo"):
                lost += float(t.get("timeLoss"))
                ideal += (length + 100.0) / (speed * float(t.get("speedFactor")))
                n += 1
    return {"speed_mps": speed, "cars": n, "loss_share": lost / ideal, "speed_deficit_mps": speed * lost / ideal}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--speeds", default="8.33,13.89,19.44,27.78,36.11")
    ap.add_argument("--length", type=float, default=5000.0)
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--vehicles", type=int, default=100)
    a = ap.parse_args(argv)
    rows = [loss_share(float(v), a.length, a.seeds, a.vehicles) for v in a.speeds.split(",")]
    for r in rows:
        print(f"{r['speed_mps']:g} m/s: {r['loss_share']:.4f} of the ideal time ({r['speed_deficit_mps']:.3f} m/s)")
    write_result(a.out, {"figure": "SUMO's timeLoss over the ideal time of cars alone on a straight road (default car, "
                                   "Krauss sigma 0.5), per lane speed", "length_m": a.length, "seeds": a.seeds,
                         "rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The routes SUMO drives: one run of the scenario records each vehicle's route.

SUMO routes a trip or flow that has no route when the vehicle enters the network, on
its rerouting device's travel times of that moment (SUMO's "incomplete trips"), so the
path depends on the traffic and on the signals.  A static free-flow path agrees with it
for about half the trips on a grid, where many paths are equally short.  The importer
therefore runs the scenario once as configured (its own seed, routing and processing
options; none of its outputs) with ``--vehroute-output`` and gives each trip the route
SUMO drove.  Another seed drives other paths for some trips, which no static route can
follow (docs/route-choice.md has the figures).
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from dedp_sumo.errors import InputError
from dedp_sumo.importers.safexml import iter_elements, parse_bytes_safely

#: sections of a .sumocfg that the routing run does not take over: its inputs are passed
#: explicitly, and outputs, logs and GUI settings would write into the user's folder
SKIPPED_SECTIONS = frozenset({"input", "output", "report", "gui_only"})
#: options the routing run sets itself
OWN_OPTIONS = frozenset({"begin", "b", "end", "e", "xml-validation", "X", "ignore-route-errors"})
#: the run's limit; past it the import stops with one line naming --trip-routing free-flow
ROUTING_TIMEOUT_S = 1800.0


def config_options(cfg: Path) -> list[str]:
    """The options of ``cfg`` outside :data:`SKIPPED_SECTIONS` as command-line options
    (``--time-to-teleport 300``, ``--seed 7``, ``--device.rerouting.adaptation-steps ...``)."""
    try:
        root = parse_bytes_safely(Path(cfg).read_bytes(), str(cfg))
    except OSError as e:
        raise InputError(f"{cfg}: cannot read the configuration ({e.strerror}); check the path") from None
    out: list[str] = []
    for section in root:
        if not isinstance(section.tag, str) or section.tag in SKIPPED_SECTIONS:
            continue
        for opt in section:
            if isinstance(opt.tag, str) and opt.get("value") is not None and opt.tag not in OWN_OPTIONS:
                out += [f"--{opt.tag}", opt.get("value", "")]
    return out


def routing_command(sc, begin_s: float, end_s: float, vehroutes: Path, log: Path) -> list[str]:
    """The ``sumo`` run that records the driven routes of scenario ``sc``
    (:class:`~dedp_sumo.importers.sumo.SumoConfig`) over ``[begin_s, end_s)``."""
    from dedp_sumo.baselines.sumo_tools import binary

    # absolute: the run starts in the scenario's folder, not in the user's
    cmd = [binary("sumo"), "--net-file", str(Path(sc.net).resolve())]
    if sc.route_files:
        cmd += ["--route-files", ",".join(str(Path(p).resolve()) for p in sc.route_files)]
    if sc.additional_files:
        cmd += ["--additional-files", ",".join(str(Path(p).resolve()) for p in sc.additional_files)]
    if sc.config is not None:
        cmd += config_options(sc.config)
    # vehicles still driving at the end keep the route they were given at insertion; a
    # trip SUMO cannot route is left to the importer, whose error names it
    return cmd + ["--begin", f"{begin_s:g}", "--end", f"{end_s:g}", "--vehroute-output", str(vehroutes),
                  "--vehroute-output.write-unfinished", "true", "--ignore-route-errors", "true",
                  "--error-log", str(log), "--no-step-log", "true", "--duration-log.disable", "true",
                  "--xml-validation", "never"]


def read_vehroutes(path: Path) -> dict[str, tuple[str, ...]]:
    """Each vehicle's final route in a ``--vehroute-output`` file (the last route of a
    rerouted vehicle's distribution)."""
    routes: dict[str, tuple[str, ...]] = {}
    for ev, el in iter_elements(path, tags={"vehicle", "person", "container"}):
        if ev == "end":
            if el.tag == "vehicle":
                edges = [r.get("edges", "") for r in el.iter("route")]
                if edges and edges[-1].split():
                    routes[el.get("id", "")] = tuple(edges[-1].split())
            el.clear()
    return routes


def driven_routes(sc, begin_s: float, end_s: float, timeout_s: float = ROUTING_TIMEOUT_S) -> dict[str, tuple[str, ...]]:
    """The route SUMO drives for every vehicle it inserts in one run of the scenario.

    Raises :class:`~dedp_sumo.errors.SimulationError` (one line, naming
    ``--trip-routing free-flow`` as the fix) if SUMO fails or times out."""
    from dedp_sumo.baselines.sumo_tools import run_tool

    cwd = (sc.config or sc.net).resolve().parent  # relative paths in options resolve as in the scenario's run
    tmp = Path(tempfile.mkdtemp(prefix="dedp-routing-"))
    vehroutes = tmp / "vehroutes.xml"
    run_tool("sumo", routing_command(sc, begin_s, end_s, vehroutes, tmp / "sumo.log"), cwd=cwd,
             input_file=sc.config or sc.net, timeout_s=timeout_s, log_path=tmp / "routing.log",
             fix="fix the scenario, or import with --trip-routing free-flow")  # a failure keeps tmp: its log is named
    try:
        return read_vehroutes(vehroutes) if vehroutes.is_file() else {}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

"""Command-line interface: argument parsing only.

Every subcommand is a pure typed function in :mod:`dedp_sumo.commands`; ``main``
parses, calls it, and is the one place that turns a :class:`DedpError` into
``ErrorName: message`` and exit status 2.  Other exceptions are bugs and keep their
tracebacks.
"""
from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path
from typing import Sequence

from dedp_sumo import clock
from dedp_sumo.errors import DedpError


def _versions() -> str:
    from importlib.metadata import PackageNotFoundError, version

    from dedp_sumo import __version__

    parts = [f"dedp-sumo {__version__}"]
    for pkg in ("torch", "numpy", "sumolib", "libsumo", "eclipse-sumo"):
        try:
            parts.append(f"{pkg} {version(pkg)}")
        except PackageNotFoundError:
            parts.append(f"{pkg} (not installed)")
    return "\n".join(parts)


class _VersionAction(argparse.Action):
    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings=option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(_versions())
        parser.exit()


def _time(s: str) -> float:
    """Seconds, or MATSim/SUMO clock time HH:MM[:SS]."""
    try:
        return clock.seconds(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{s!r} is not seconds or HH:MM[:SS]") from None


def _step(s: str) -> float | str:
    """Seconds, or ``auto``."""
    if s == "auto":
        return s
    try:
        return float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{s!r} is not seconds or auto") from None


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="dedp-sumo", description="Optimal traffic control by DEDP + expectation propagation, validated in SUMO.")
    p.add_argument("--version", action=_VersionAction, help="print the versions of dedp-sumo, torch, sumolib and libsumo")
    sub = p.add_subparsers(dest="command", required=True)

    imp = sub.add_parser("import-network", help="turn a SUMO or MATSim scenario into a model file")
    imp.add_argument("source", type=Path, help=".sumocfg, .net.xml[.gz] or MATSim network.xml[.gz]")
    imp.add_argument("--plans", type=Path, help="MATSim plans/population file (v4, v5, v6; plain or gzip)")
    imp.add_argument("--routes", type=Path, nargs="+", default=[], help="SUMO route/trip/flow files (with a .net.xml)")
    imp.add_argument("--begin", type=_time, help="simulation begin (s or HH:MM:SS); default from the .sumocfg or 0")
    imp.add_argument("--end", type=_time, help="simulation end; default from the .sumocfg or 24:00:00")
    imp.add_argument("--step", type=_step, default="auto",
                     help="model time step in seconds, or 'auto' (default): the longest of 60, 30, 20, 15, 10, 6, 5, 4, 3, "
                          "2, 1 s at which the demand's trips take at most twice their free-flow time in the model (a vehicle "
                          "crosses at most one chain of serial links per step)")
    imp.add_argument("--sample-factor", type=float, default=None,
                     help="each modelled individual stands for 1/f vehicles; capacities are scaled by f "
                          "(default: a MATSim config's qsim flowCapacityFactor, else 1)")
    imp.add_argument("--route-choice", choices=("destination", "any"), default="destination",
                     help="which splits optimize may control: 'destination' (default) only where the through traffic is bound "
                          "for one facility; 'any' the paper's aggregate splits, also where it is bound for several (the model "
                          "then cannot tell who arrives where)")
    imp.add_argument("--road-model", choices=("cells", "memoryless"), default="cells",
                     help="'cells' (default): each link a chain of cells, one per step of its free-flow time, so that a "
                          "vehicle needs its free-flow time and a platoon keeps its shape; 'memoryless': each link one "
                          "location that vehicles leave at a constant rate (geometric travel times)")
    imp.add_argument("--trip-routing", choices=("sumo", "free-flow"), default="sumo",
                     help="SUMO trips and flows without routes: 'sumo' (default) take the route SUMO drives each on in one "
                          "run of the scenario (its own seed and options), 'free-flow' the free-flow shortest path")
    imp.add_argument("-o", "--output", type=Path, required=True, help="model file to write (.json or .json.gz)")
    imp.add_argument("--json", action="store_true", help="print the summary as one JSON object")

    for name, module, help_ in SUBCOMMANDS:
        importlib.import_module(module).add_arguments(sub.add_parser(name, help=help_))
    return p


#: (name, module with add_arguments(parser), help); each module sets ``run`` on its parser
SUBCOMMANDS = (
    ("optimize", "dedp_sumo.commands.optimize", "learn control rates with the EP optimizer"),
    ("benchmark", "dedp_sumo.commands.benchmark", "compare EP with the PG, AC and GPS baselines (the paper's Table 1)"),
    ("validate", "dedp_sumo.commands.validate", "replay the learned policies and the baselines in SUMO and report"),
    ("control", "dedp_sumo.commands.control", "run a scenario in SUMO with the run's controller driving its traffic lights"),
)


def parse(argv: Sequence[str]) -> argparse.Namespace:
    """The arguments; for a subcommand that passes options on (``control``), what
    follows the first ``--`` is kept whole as ``sumo_options``."""
    argv = list(argv)
    parser = build_parser()
    if "--" in argv:
        cut = argv.index("--")
        args = parser.parse_args(argv[:cut])
        if hasattr(args, "sumo_options"):
            args.sumo_options = argv[cut + 1:]
            return args
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(sys.argv[1:] if argv is None else argv)
    try:
        if args.command == "import-network":
            from dedp_sumo.commands.import_network import import_network

            model = import_network(
                args.source, args.output, plans=args.plans, routes=args.routes, begin_s=args.begin,
                end_s=args.end, step_s=args.step, sample_factor=args.sample_factor, route_choice=args.route_choice,
                road_cells=args.road_model == "cells", trip_routing=args.trip_routing,
            )
            s = model.summary()
            if args.json:
                print(json.dumps(s))
            else:
                print(
                    f"{args.output}: {s['road_links']} road links, {s['facilities']} facilities, {s['events']} events, "
                    f"{s['agents']} agents, {s['signals']} signals ({s['signal_phases']} phases), "
                    f"{s['diverges']} diverges; {s['steps']} steps of {s['step_s']:g} s from {s['begin_s']:g} s ({s['source_format']})"
                    + (f"; links as {s['cells']} cells" if s["road_cells"] else "")
                    + (f"; {s['driven_routes']} trips on the routes SUMO drove" if s["driven_routes"] else "")
                )
            warning = model.resolution_warning()
            if warning:
                print(warning, file=sys.stderr)
            from dedp_sumo.model.webster import added_phases, replaced, unserved

            stuck = unserved(model)
            if stuck:
                names = ", ".join(f"{tl}: {a} -> {b}" for tl, a, b in stuck[:5]) + (", ..." if len(stuck) > 5 else "")
                print(f"{args.output}: {len(stuck)} movement(s) with demand get green in no phase of their traffic light's "
                      f"program ({names}); their vehicles wait for ever, in the model and in SUMO, whatever the timing: "
                      f"add a phase that serves them (netedit), or route the demand elsewhere", file=sys.stderr)
            added = added_phases(model)
            if added:
                names = ", ".join(f"{tl}: {a}" for tl, a in added[:5]) + (", ..." if len(added) > 5 else "")
                print(f"{args.output}: {len(added)} approach(es) with demand get green in no phase of their traffic light's "
                      f"program ({names}); the model adds a phase for each, in which that approach alone is green, "
                      f"times those programs by Webster's plan, and optimize starts from and writes them; to keep your "
                      f"own phases instead, add one that serves them (netedit)", file=sys.stderr)
            fixed = {tl for tl, _a in added}
            stuck_programs = [sp for sp in replaced(model) if sp.id not in fixed]
            if stuck_programs:
                cycles = [sp.cycle_s for sp in stuck_programs]
                ids = ", ".join(sp.id for sp in stuck_programs[:5]) + (", ..." if len(stuck_programs) > 5 else "")
                print(f"{args.output}: {len(cycles)} traffic light program(s) never switch within the horizon ({ids}); the "
                      f"model runs Webster plans for the demand instead (cycles {min(cycles):g}-{max(cycles):g} s), which "
                      f"optimize starts from and writes", file=sys.stderr)
            return 0
        return args.run(args)
    except DedpError as e:
        print(f"{type(e).__name__}: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        print("Interrupted", file=sys.stderr)
        return 130

"""SUMO's own tools as building blocks of the baselines.

* where SUMO is: :func:`sumo_home`, :func:`binary`, :func:`tool_script`;
* running ``duarouter``, ``duaIterate.py``, ``tlsCycleAdaptation.py`` as subprocesses
  with a timeout (:func:`run_tool`): any failure becomes one
  :class:`SimulationError` line naming the tool, the input file, SUMO's first error
  line and the fix, with the full log kept next to the outputs;
* preparing once: :class:`Cache` keys a baseline's outputs by the content of its
  inputs, the options and the SUMO version, so a rerun reuses them;
* demand: :func:`demand_as_trips` turns vehicles with routes into trips that keep their
  stops (so ``duarouter`` routes through the stops in order), :func:`route_demand`
  routes trips with ``duarouter``, :func:`read_routed` reads the result back.

XML is read only through :mod:`dedp_sumo.importers.safexml`; outputs are written to a
private temporary folder or with :func:`atomic_write` and renamed into place.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Iterator, Sequence
from xml.etree.ElementTree import Element
from xml.sax.saxutils import quoteattr

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import SimulationError
from dedp_sumo.importers import safexml
from dedp_sumo.replay.plan import Scenario

#: bump when a baseline's outputs change meaning for the same inputs (invalidates caches)
CACHE_VERSION = 1


# --------------------------------------------------------------------------- locating SUMO

def sumo_home() -> Path:
    """``$SUMO_HOME`` if it has ``bin/``, else the eclipse-sumo wheel's."""
    env = os.environ.get("SUMO_HOME")
    if env and (Path(env) / "bin").is_dir():
        return Path(env)
    try:
        import sumo  # the eclipse-sumo wheel
    except ImportError:
        sumo = None
    if sumo is not None and (Path(sumo.SUMO_HOME) / "bin").is_dir():
        return Path(sumo.SUMO_HOME)
    raise SimulationError("SUMO_HOME: SUMO not found; install eclipse-sumo (pip) or set SUMO_HOME to a SUMO installation")


def binary(name: str) -> str:
    """Path of a SUMO executable (``sumo``, ``duarouter``, ...)."""
    try:
        exe = sumo_home() / "bin" / name
        if exe.is_file() and os.access(exe, os.X_OK):
            return str(exe)
    except SimulationError:
        pass
    found = shutil.which(name)
    if found:
        return found
    raise SimulationError(f"{name}: SUMO binary not found; install eclipse-sumo (pip) or set SUMO_HOME")


def tool_script(relpath: str) -> Path:
    """A script under ``$SUMO_HOME/tools`` (``tlsCycleAdaptation.py``, ``assign/duaIterate.py``)."""
    p = sumo_home() / "tools" / relpath
    if not p.is_file():
        raise SimulationError(f"{relpath}: not found under {sumo_home() / 'tools'}; install a complete SUMO (eclipse-sumo wheel or SUMO_HOME)")
    return p


def tool_env() -> dict[str, str]:
    """Environment for SUMO tools: SUMO_HOME set, the tools folder importable
    (sumolib), and the binaries' folder first on PATH (duaIterate finds them there)."""
    home = sumo_home()
    env = dict(os.environ)
    env["SUMO_HOME"] = str(home)
    env["PATH"] = str(home / "bin") + os.pathsep + env.get("PATH", "")
    env["PYTHONPATH"] = str(home / "tools") + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def sumo_version() -> str:
    try:
        out = subprocess.run([binary("sumo"), "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    return out.splitlines()[0].strip() if out else "unknown"


def resolved(scenario: Scenario) -> Scenario:
    """The scenario with absolute paths: tools run in their own working folders."""
    import dataclasses

    return dataclasses.replace(
        scenario, sumocfg=Path(scenario.sumocfg).resolve(), net_file=Path(scenario.net_file).resolve(),
        route_files=tuple(Path(p).resolve() for p in scenario.route_files),
        additional_files=tuple(Path(p).resolve() for p in scenario.additional_files))


# --------------------------------------------------------------------------- running tools

def _first_error(log: str) -> str:
    """SUMO's first error line (or the last lines of a Python traceback)."""
    lines = [l.strip() for l in log.splitlines() if l.strip()]
    for l in lines:
        if l.startswith("Error:") or l.startswith("Quitting"):
            return l
    tb = [i for i, l in enumerate(lines) if l.startswith("Traceback")]
    if tb:
        return lines[-1]
    for l in lines:
        if "error" in l.lower() or "failed" in l.lower():
            return l
    return lines[-1] if lines else "no output"


def run_tool(tool: str, cmd: Sequence[str | os.PathLike], *, cwd: Path, input_file: Path, fix: str,
             timeout_s: float, log_path: Path, side_logs: Sequence[str] = ()) -> str:
    """Run one SUMO tool; return its output.  ``log_path`` gets stdout+stderr either way,
    followed by ``side_logs`` (log files the tool writes in ``cwd``, searched first for
    the error, e.g. duaIterate's ``dua.log`` with duarouter's and sumo's messages).

    Failures (non-zero exit, timeout, a binary that cannot start) raise one line:
    ``<tool> <input>: <what SUMO said>; <fix> (log: <log_path>)``."""
    cmd = [str(c) for c in cmd]
    try:
        # own process group: a timeout or Ctrl-C also ends the sumo/duarouter runs a
        # Python tool started
        proc = subprocess.Popen(cmd, cwd=cwd, env=tool_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, errors="replace", start_new_session=True)
    except OSError as e:
        raise SimulationError(f"{tool} {input_file}: cannot start ({e.strerror}); {fix}") from None
    try:
        out, _ = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        out, _ = proc.communicate()
        _write_log(log_path, cmd, (out or "") + _side(cwd, side_logs)[1])
        raise SimulationError(f"{tool} {input_file}: timed out after {timeout_s:.0f} s; "
                              f"reduce the demand or the horizon, or raise the timeout (log: {log_path})") from None
    except BaseException:
        _kill_group(proc)
        proc.communicate()
        raise
    out, rc = out or "", proc.returncode
    side, side_text = _side(cwd, side_logs)
    _write_log(log_path, cmd, out + side_text)
    if rc != 0:
        msg = " ".join(_first_error(side if "Error:" in side else out).split())[:300]
        raise SimulationError(f"{tool} {input_file}: failed (exit {rc}): {msg}; {fix} (log: {log_path})")
    return out


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _side(cwd: Path, names: Sequence[str]) -> tuple[str, str]:
    """(contents, contents with headers) of the side logs that exist."""
    raw, framed = [], []
    for n in names:
        p = Path(cwd) / n
        if p.is_file():
            text = p.read_text(errors="replace")
            raw.append(text)
            framed.append(f"\n===== {n} =====\n{text}")
    return "\n".join(raw), "".join(framed)


def _write_log(path: Path, cmd: Sequence[str], out: str) -> None:
    with atomic_write(path) as fh:
        fh.write(" ".join(cmd) + "\n\n" + out)


@dataclass(frozen=True)
class Cache:
    """Outputs of one preparation step in ``folder``, valid while ``key`` matches.

    The key file is written last (atomically), so an interrupted preparation is
    simply redone."""

    folder: Path
    key: str
    #: several steps may share a folder; each has its own key file
    name: str = "prepared"

    @staticmethod
    def for_inputs(folder: Path, files: Iterable[Path], options: dict, name: str = "prepared") -> "Cache":
        h = hashlib.sha256()
        h.update(json.dumps({"cache_version": CACHE_VERSION, "sumo": sumo_version(), "options": options},
                            sort_keys=True, default=str).encode())
        for f in files:
            h.update(str(Path(f).name).encode() + b"\0")
            with open(f, "rb") as fh:
                for block in iter(lambda: fh.read(1 << 20), b""):
                    h.update(block)
        return Cache(Path(folder), h.hexdigest(), name)

    @property
    def key_file(self) -> Path:
        return self.folder / f"{self.name}.json"

    def valid(self, outputs: Iterable[Path]) -> bool:
        try:
            stored = json.loads(self.key_file.read_text())
        except (OSError, ValueError):
            return False
        return stored.get("key") == self.key and all(Path(o).is_file() for o in outputs)

    def stored(self) -> dict:
        return json.loads(self.key_file.read_text()).get("info", {})

    def commit(self, info: dict | None = None) -> None:
        with atomic_write(self.key_file) as fh:
            json.dump({"key": self.key, "info": info or {}}, fh, indent=1, sort_keys=True)


def scratch_dir(folder: Path, prefix: str) -> Path:
    """A fresh private folder beside the outputs (same file system: renames are atomic)."""
    folder.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f".{prefix}-", dir=folder))


def move_into_place(src: Path, dst: Path) -> None:
    dst.parent.mkdir(parents=True, exist_ok=True)
    os.replace(src, dst)


# --------------------------------------------------------------------------- XML helpers

def top_level(path: Path) -> Iterator[Element]:
    """Every child of the document element, complete, then detached (flat memory).
    A document whose root is itself a demand element yields that root."""
    depth = 0
    root: Element | None = None
    single = False
    for ev, el in safexml.iter_elements(path):
        if ev == "start":
            if depth == 0:
                root = el
                single = el.tag in ("vehicle", "trip", "flow", "tlLogic", "route", "person", "vType")
            depth += 1
            continue
        depth -= 1
        if root is None:
            continue
        if single and depth == 0:
            yield root
        elif not single and depth == 1:
            yield el
            del root[:]


def element_xml(el: Element, indent: str = "    ", level: int = 1, drop: Sequence[str] = ()) -> str:
    """``el`` (attributes in document order, children, no text) as indented XML."""
    pad = indent * level
    attrs = "".join(f" {k}={quoteattr(v)}" for k, v in el.attrib.items() if k not in drop)
    kids = [c for c in el if isinstance(c.tag, str)]
    if not kids:
        return f"{pad}<{el.tag}{attrs}/>"
    inner = "\n".join(element_xml(c, indent, level + 1) for c in kids)
    return f"{pad}<{el.tag}{attrs}>\n{inner}\n{pad}</{el.tag}>"


def _tag_xml(tag: str, attrs: dict[str, str], children: Sequence[Element], level: int = 1) -> str:
    el = Element(tag, attrs)
    el.extend(children)
    return element_xml(el, level=level)


# --------------------------------------------------------------------------- demand handling

@dataclass(frozen=True)
class DemandSummary:
    vehicles: int  # vehicles, trips and flows (persons not counted)
    converted: int  # vehicles and flows with a route turned into trips
    with_stops: int


def _route_of(el: Element, named: dict[str, Element], path: Path) -> Element | None:
    """The route a vehicle/flow drives: embedded, by reference, or the most probable of
    a route distribution."""
    for c in el:
        if c.tag == "route":
            return c
        if c.tag == "routeDistribution":
            return _most_probable(c, named)
    ref = el.get("route")
    if ref is not None:
        r = named.get(ref)
        if r is None:
            raise SimulationError(f"{path} <{el.tag} id='{el.get('id')}'>: route '{ref}' is not defined before it; "
                                  f"define the route earlier in the file")
        return _most_probable(r, named) if r.tag == "routeDistribution" else r
    return None


def _most_probable(dist: Element, named: dict[str, Element]) -> Element | None:
    best, best_p = None, -1.0
    for r in dist:
        if r.tag != "route":
            continue
        if r.get("refId"):
            r = named.get(r.get("refId"), r)
        p = float(r.get("probability", "1") or 1)
        if p > best_p:
            best, best_p = r, p
    return best


def demand_as_trips(route_files: Sequence[Path], out: Path) -> DemandSummary:
    """Write every vehicle and flow of ``route_files`` as a trip (from its route's first
    edge to its last), keeping attributes, stops (route stops first, then the
    vehicle's, as SUMO orders them) and params; trips, persons and vTypes pass
    through.  duarouter then routes each trip through its stop edges in order."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             "<!-- generated by dedp-sumo baselines: the scenario's demand as trips (stops kept) -->", "<routes>"]
    vehicles = converted = with_stops = 0
    named: dict[str, Element] = {}
    for path in route_files:
        for el in top_level(Path(path)):
            tag = el.tag
            if tag in ("route", "routeDistribution") and el.get("id"):
                named[el.get("id")] = el
                continue
            if tag not in ("vehicle", "flow"):
                if tag in ("trip",):
                    vehicles += 1
                    with_stops += any(c.tag == "stop" for c in el)
                lines.append(element_xml(el))
                continue
            vehicles += 1
            route = _route_of(el, named, Path(path))
            if route is None:  # a flow given by from/to already is a trip-like definition
                lines.append(element_xml(el))
                continue
            edges = route.get("edges", "").split()
            if not edges:
                raise SimulationError(f"{path} <{tag} id='{el.get('id')}'>: empty route; give the route its edges")
            stops = [c for c in route if c.tag == "stop"] + [c for c in el if c.tag == "stop"]
            rest = [c for c in el if c.tag not in ("route", "routeDistribution", "stop")]
            attrs = {k: v for k, v in el.attrib.items() if k != "route"}
            attrs["from"], attrs["to"] = edges[0], edges[-1]
            lines.append(_tag_xml("trip" if tag == "vehicle" else "flow", attrs, [*stops, *rest]))
            converted += 1
            with_stops += bool(stops)
    lines.append("</routes>")
    with atomic_write(out) as fh:
        fh.write("\n".join(lines) + "\n")
    return DemandSummary(vehicles, converted, with_stops)


def route_demand(net: Path, demand: Path, additional_files: Sequence[Path], out: Path, *, log_dir: Path,
                 timeout_s: float, extra: Sequence[str] = ()) -> Path:
    """``duarouter`` with free-flow travel times (no weights): every trip gets the
    fastest route through its stops.  Written to ``out`` atomically."""
    tmp = scratch_dir(out.parent, "duarouter")
    try:
        routed = tmp / out.name
        cmd = [binary("duarouter"), "--net-file", net, "--route-files", demand, "--output-file", routed,
               "--no-step-log", "true", "--alternatives-output", tmp / "alternatives.xml", *extra]
        adds = [str(a) for a in additional_files if has_demand_or_stops(Path(a))]
        if adds:
            cmd += ["--additional-files", ",".join(adds)]
        run_tool("duarouter", cmd, cwd=tmp, input_file=demand, timeout_s=timeout_s,
                 log_path=log_dir / "duarouter.log",
                 fix="check that every trip's edges exist and are connected for its vehicle class")
        if not routed.is_file():
            raise SimulationError(f"duarouter {demand}: wrote no route file; check the demand file")
        drop_vtypes(routed, additional_vtypes(additional_files))
        move_into_place(routed, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out


def has_demand_or_stops(path: Path) -> bool:
    """Additional files duarouter needs: vTypes, routes, stopping places, TAZ."""
    wanted = {"vType", "vTypeDistribution", "route", "busStop", "trainStop", "containerStop", "parkingArea",
              "chargingStation", "taz", "tazs"}
    return any(el.tag in wanted for el in top_level(path))


def additional_vtypes(additional_files: Sequence[Path]) -> set[str]:
    """vType ids the additional files define: a route file must not define them again."""
    return {el.get("id", "") for a in additional_files for el in top_level(Path(a))
            if el.tag in ("vType", "vTypeDistribution")}


def drop_vtypes(path: Path, ids: set[str]) -> None:
    """Remove the definitions of ``ids`` from a route file that SUMO loads together with
    the additional files defining them (duarouter copies them into its output)."""
    if not ids:
        return
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<routes>"]
    for el in top_level(path):
        if el.tag in ("vType", "vTypeDistribution") and el.get("id") in ids:
            continue
        lines.append(element_xml(el))
    lines.append("</routes>")
    with atomic_write(path) as fh:
        fh.write("\n".join(lines) + "\n")


@dataclass(frozen=True)
class RoutedVehicle:
    id: str
    depart: str
    edges: tuple[str, ...]
    stop_edges: tuple[str, ...]


def read_routed(path: Path) -> list[RoutedVehicle]:
    """Vehicles of a routed file (duarouter/duaIterate output): route and stop edges."""
    out: list[RoutedVehicle] = []
    for el in top_level(Path(path)):
        if el.tag not in ("vehicle", "flow"):
            continue
        route = next((c for c in el if c.tag == "route"), None)
        edges = tuple(route.get("edges", "").split()) if route is not None else ()
        stops = tuple(_lane_edge(s.get("lane") or s.get("edge") or "") for s in el if s.tag == "stop")
        out.append(RoutedVehicle(el.get("id", ""), el.get("depart", el.get("begin", "")), edges, stops))
    return out


def _lane_edge(lane: str) -> str:
    return lane.rsplit("_", 1)[0] if "_" in lane else lane


def python() -> str:
    """The interpreter for SUMO's Python tools (the one running dedp-sumo: it has sumolib)."""
    return sys.executable

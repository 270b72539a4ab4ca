"""Signal baselines: SUMO's adaptive controllers and Webster's fixed-time plans, on the
scenario's own phases.

* ``actuated`` / ``delay_based``: for every traffic light a copy of the program SUMO
  runs (the last ``tlLogic`` loaded per id, from the net and then the scenario's
  additional files in order) with ``type`` actuated / delay_based, a new programID and
  the same phases; green phases get netconvert's defaults ``minDur`` 5 s and
  ``maxDur`` 50 s where they have none, yellow and all-red phases stay fixed.  A
  ``tlLogic`` loaded later with a new programID becomes the active program (checked by
  the tests through libsumo), and SUMO builds the detectors these controllers need
  itself (induction loops for actuated, lane-area detectors for delay_based).
* ``webster``: SUMO's ``tools/tlsCycleAdaptation.py`` (Webster's cycle and green
  splits from the hourly flows per lane group) on the scenario's demand routed at free
  flow by duarouter (the tool needs routes; trips have none).  Its green times are put
  into the program SUMO runs; yellow and all-red keep the scenario's durations.
"""
from __future__ import annotations

import shutil
import statistics
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import SignalProgramError, SimulationError
from dedp_sumo.replay.max_pressure import MaxPressureSpec
from dedp_sumo.replay.plan import ReplayPlan, Scenario
from dedp_sumo.baselines import sumo_tools

#: netconvert's defaults for actuated programs (--tls.min-dur, --tls.max-dur)
MIN_DUR_S = 5.0
MAX_DUR_S = 50.0
#: program types whose phases can be copied into an actuated/delay_based program
_CONVERTIBLE = {"static", "actuated", "delay_based"}
TOOL_TIMEOUT_S = 1800.0


@dataclass(frozen=True)
class Phase:
    #: every attribute as written (duration, state, minDur, name, next, ...)
    attrs: tuple[tuple[str, str], ...]

    def get(self, key: str, default: str | None = None) -> str | None:
        return dict(self.attrs).get(key, default)

    @property
    def state(self) -> str:
        return self.get("state", "") or ""

    @property
    def duration_s(self) -> float:
        return float(self.get("duration", "0") or 0)


@dataclass(frozen=True)
class Program:
    tls_id: str
    program_id: str
    type: str
    offset: str
    phases: tuple[Phase, ...]
    params: tuple[tuple[str, str], ...]
    source: Path

    @property
    def cycle_s(self) -> float:
        return sum(p.duration_s for p in self.phases)


def is_green(state: str) -> bool:
    """A phase that serves traffic: some green, nothing in transition (yellow, red-yellow)."""
    return any(c in "Gg" for c in state) and not any(c in "yYu" for c in state)


def _program(el, source: Path) -> Program:
    tid = el.get("id", "")
    phases = tuple(Phase(tuple(p.attrib.items())) for p in el if p.tag == "phase")
    if not phases and el.get("type", "static") != "off":
        raise SignalProgramError(f"{source} <tlLogic id='{tid}' programID='{el.get('programID')}'>: no phases; "
                                 f"add <phase> elements or remove the program")
    params = tuple((p.get("key", ""), p.get("value", "")) for p in el if p.tag == "param")
    return Program(tid, el.get("programID", "0"), el.get("type", "static"), el.get("offset", "0"), phases, params,
                   source)


def _scan_programs(scenario: Scenario) -> tuple[dict[str, Program], set[str]]:
    active: dict[str, Program] = {}
    ids: set[str] = set()
    for f in (scenario.net_file, *scenario.additional_files):
        for el in sumo_tools.top_level(Path(f)):
            if el.tag == "tlLogic":
                p = _program(el, Path(f))
                active[p.tls_id] = p
                ids.add(p.program_id)
    return active, ids


def read_programs(scenario: Scenario) -> dict[str, Program]:
    """The program SUMO runs per traffic light: the last ``tlLogic`` loaded for its id,
    reading the net and then the additional files in load order."""
    return _scan_programs(scenario)[0]


def program_ids(scenario: Scenario) -> set[str]:
    """Every programID the scenario defines (a new program must not reuse one)."""
    return _scan_programs(scenario)[1]


def _fmt(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:.2f}".rstrip("0").rstrip(".")


def _phase_xml(attrs: dict[str, str]) -> str:
    return "        <phase" + "".join(f" {k}={quoteattr(v)}" for k, v in attrs.items()) + "/>"


def _tl_xml(p: Program, type_: str, program_id: str, phases: list[dict[str, str]]) -> list[str]:
    lines = [f"    <tlLogic id={quoteattr(p.tls_id)} type={quoteattr(type_)} programID={quoteattr(program_id)} "
             f"offset={quoteattr(p.offset)}>"]
    lines += [_phase_xml(a) for a in phases]
    lines += [f"        <param key={quoteattr(k)} value={quoteattr(v)}/>" for k, v in p.params]
    lines.append("    </tlLogic>")
    return lines


def adaptive_phases(p: Program, min_dur_s: float = MIN_DUR_S, max_dur_s: float = MAX_DUR_S) -> list[dict[str, str]]:
    """The program's phases with minDur/maxDur on green phases where absent (the
    duration stays the initial one and lies within them); transitions stay fixed."""
    out = []
    for ph in p.phases:
        a = dict(ph.attrs)
        if is_green(ph.state):
            d = ph.duration_s
            a.setdefault("minDur", _fmt(min(min_dur_s, d)))
            a.setdefault("maxDur", _fmt(max(max_dur_s, d)))
        out.append(a)
    return out


def _unique_program_id(wanted: str, taken: set[str]) -> str:
    pid, k = wanted, 1
    while pid in taken:
        pid, k = f"{wanted}_{k}", k + 1
    return pid


def _header(what: str) -> list[str]:
    return ['<?xml version="1.0" encoding="UTF-8"?>', f"<!-- generated by dedp-sumo baselines: {what} -->",
            "<additional>"]


def _has_waut(scenario: Scenario) -> bool:
    return any(el.tag == "WAUT" for f in scenario.additional_files for el in sumo_tools.top_level(Path(f)))


def _signal_inputs(scenario: Scenario) -> list[Path]:
    return [scenario.net_file, *scenario.additional_files]


def prepare_adaptive(kind: str, scenario: Scenario, work_dir: Path) -> ReplayPlan:
    """``kind`` is ``actuated`` or ``delay_based``."""
    scenario = sumo_tools.resolved(scenario)
    folder = Path(work_dir).resolve() / kind
    out = folder / f"{kind}.add.xml"
    cache = sumo_tools.Cache.for_inputs(folder, _signal_inputs(scenario),
                                        {"kind": kind, "min_dur": MIN_DUR_S, "max_dur": MAX_DUR_S})
    if not cache.valid([out]):
        programs, taken = _scan_programs(scenario)
        if not programs:
            raise SignalProgramError(f"{scenario.net_file}: the scenario has no traffic-light programs; "
                                     f"the {kind} baseline needs signals (drop it from --baselines)")
        pid = _unique_program_id(kind, taken)
        lines = _header(f"SUMO's {kind} controller on the scenario's phases (minDur {_fmt(MIN_DUR_S)} s, "
                        f"maxDur {_fmt(MAX_DUR_S)} s on green phases where absent)")
        kept = []
        for p in programs.values():
            if p.type not in _CONVERTIBLE:
                kept.append(p.tls_id)
                continue
            lines += _tl_xml(p, kind, pid, adaptive_phases(p))
        lines.append("</additional>")
        with atomic_write(out) as fh:
            fh.write("\n".join(lines) + "\n")
        cache.commit({"program_id": pid, "converted": len(programs) - len(kept), "kept": kept})
    info = cache.stored()
    notes = (f"SUMO type={kind} on the scenario's phases, programID {info['program_id']}; green phases minDur "
             f"{_fmt(MIN_DUR_S)} s / maxDur {_fmt(MAX_DUR_S)} s where absent (netconvert defaults), transitions fixed; "
             f"detectors built by SUMO; {info['converted']} signals converted")
    if info["kept"]:
        notes += f", kept as they are (type not convertible): {', '.join(info['kept'])}"
    if _has_waut(scenario):
        notes += "; warning: the scenario's WAUTs may switch signals back to their own programs"
    return ReplayPlan(kind, additional_files=(out,), notes=notes)


def prepare_actuated(scenario: Scenario, work_dir: Path) -> ReplayPlan:
    return prepare_adaptive("actuated", scenario, work_dir)


def prepare_delay_based(scenario: Scenario, work_dir: Path) -> ReplayPlan:
    return prepare_adaptive("delay_based", scenario, work_dir)


# --------------------------------------------------------------------------- Webster

def _transition_time(p: Program) -> float:
    """Yellow time of the program: the typical duration of its yellow phases."""
    ys = [ph.duration_s for ph in p.phases if any(c in "yY" for c in ph.state) and ph.duration_s > 0]
    return statistics.median(ys) if ys else 3.0


def prepare_webster(scenario: Scenario, work_dir: Path, *, timeout_s: float = TOOL_TIMEOUT_S) -> ReplayPlan:
    from dedp_sumo.baselines.routes import free_flow_routes

    scenario = sumo_tools.resolved(scenario)
    work_dir = Path(work_dir).resolve()
    folder = work_dir / "webster"
    out = folder / "webster.add.xml"
    programs, taken = _scan_programs(scenario)
    if not programs:
        raise SignalProgramError(f"{scenario.net_file}: the scenario has no traffic-light programs; "
                                 f"the webster baseline needs signals (drop it from --baselines)")
    yellow = max(1, round(statistics.median(_transition_time(p) for p in programs.values())))
    routed = free_flow_routes(scenario, work_dir, timeout_s=timeout_s)
    cache = sumo_tools.Cache.for_inputs(folder, [*_signal_inputs(scenario), routed], {"yellow": yellow})
    if not cache.valid([out]):
        tmp = sumo_tools.scratch_dir(folder, "webster")
        try:
            tool_out = tmp / "tlsAdaptation.add.xml"
            sumo_tools.run_tool(
                "tlsCycleAdaptation.py",
                [sumo_tools.python(), sumo_tools.tool_script("tlsCycleAdaptation.py"), "--net-file", scenario.net_file,
                 "--route-files", routed, "--output-file", tool_out, "--yellow-time", str(yellow),
                 "--program", "webster"],
                cwd=tmp, input_file=routed, timeout_s=timeout_s, log_path=folder / "tlsCycleAdaptation.log",
                fix="check that the routed demand passes the traffic lights within one hour")
            adapted = _read_tool_programs(tool_out)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
        info = _write_webster(programs, _unique_program_id("webster", taken), adapted, out)
        cache.commit(info)
    info = cache.stored()
    notes = (f"tlsCycleAdaptation.py (Webster) on the demand routed at free flow by duarouter, peak hour, yellow "
             f"{yellow} s as in the scenario; programID {info['program_id']}; {info['adapted']} signals adapted, "
             f"cycles {info['cycle_min']}-{info['cycle_max']} s (scenario: {info['orig_cycle_min']}-{info['orig_cycle_max']} s)")
    if info["unchanged"]:
        notes += f"; kept as they are (no flow or other phases than the tool's): {', '.join(info['unchanged'])}"
    if scenario.scale != 1.0:
        notes += f"; flows counted unscaled (the tool has no --scale; the scenario runs with scale {scenario.scale:g})"
    return ReplayPlan("webster", additional_files=(out,), notes=notes)


def _read_tool_programs(path: Path) -> dict[str, list[list[Phase]]]:
    """tlsCycleAdaptation writes one program per program of the net; keep them all."""
    out: dict[str, list[list[Phase]]] = {}
    if not path.is_file():
        raise SimulationError(f"tlsCycleAdaptation.py {path}: wrote no output; check the net and the routes")
    for el in sumo_tools.top_level(path):
        if el.tag == "tlLogic":
            out.setdefault(el.get("id", ""), []).append([Phase(tuple(p.attrib.items())) for p in el if p.tag == "phase"])
    return out


def _write_webster(programs: dict[str, Program], pid: str, adapted: dict[str, list[list[Phase]]], out: Path) -> dict:
    """Webster's green durations on the program SUMO runs, where the tool saw the same
    phases (it reads only the net's programs); yellow and all-red stay as they are."""
    lines = _header("Webster's cycle and green splits from SUMO's tlsCycleAdaptation.py")
    unchanged, cycles, orig_cycles = [], [], []
    for p in programs.values():
        states = [ph.state for ph in p.phases]
        match = next((cand for cand in adapted.get(p.tls_id, []) if [c.state for c in cand] == states), None)
        if match is None or p.type not in _CONVERTIBLE:
            unchanged.append(p.tls_id)
            continue
        phases = []
        for ph, new in zip(p.phases, match):
            a = {k: v for k, v in ph.attrs if k not in ("minDur", "maxDur")}
            if is_green(ph.state):
                a["duration"] = _fmt(max(1.0, new.duration_s))
            phases.append(a)
        cycles.append(sum(float(a["duration"]) for a in phases))
        orig_cycles.append(p.cycle_s)
        lines += _tl_xml(p, "static", pid, phases)
    lines.append("</additional>")
    with atomic_write(out) as fh:
        fh.write("\n".join(lines) + "\n")
    return {"program_id": pid, "adapted": len(cycles), "unchanged": unchanged,
            "cycle_min": _fmt(min(cycles)) if cycles else "-", "cycle_max": _fmt(max(cycles)) if cycles else "-",
            "orig_cycle_min": _fmt(min(orig_cycles)) if orig_cycles else "-",
            "orig_cycle_max": _fmt(max(orig_cycles)) if orig_cycles else "-"}


def prepare_max_pressure(scenario: Scenario, work_dir: Path | None = None, spec: MaxPressureSpec | None = None) -> ReplayPlan:
    if not read_programs(scenario):
        raise SignalProgramError(f"{scenario.net_file}: the scenario has no traffic-light programs; "
                                 f"the max_pressure baseline needs signals (drop it from --baselines)")
    spec = spec or MaxPressureSpec()
    return ReplayPlan("max_pressure", controller=spec, notes=spec.describe())

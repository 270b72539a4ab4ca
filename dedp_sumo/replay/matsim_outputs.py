"""MATSim-native output for a learned policy: ``plans.xml.gz`` (population v6).

Every agent of the model becomes a ``<person>`` with one selected ``<plan>``: its
activities (type, link, and the coordinates the input plans gave them) and its car
legs, each with the learned departure time as ``dep_time`` and as the ``end_time``
of the activity before it, and the learned route as a ``<route type="links">`` over
the MATSim network's link ids.  Where departures are not learned (or fell back) the
activities keep the plans' own ``end_time`` / ``max_dur`` and the legs their own
``dep_time``; where routes are not learned every leg keeps the demand's own route.

The input plans, when they can be found, are streamed alongside: their population
``<attributes>`` (e.g. the coordinate reference system), each person's attributes and
the activity coordinates are kept, and the persons the model has no agent for (other
modes, no trip) are copied as they are, so the file replaces the input population
in a MATSim run.  Activities the importer merged (same type and link, joined by an
empty leg) are written as the one activity the model has.
"""
from __future__ import annotations

import gzip
import io
import math
from pathlib import Path
from typing import IO, Iterator
from xml.etree import ElementTree as ET
from xml.etree.ElementTree import Element
from xml.sax.saxutils import escape, quoteattr

from dedp_sumo.atomic import atomic_write
from dedp_sumo.importers.matsim import _stream, selected_plan
from dedp_sumo.model.core import Agent, Model

HEADER = ('<?xml version="1.0" encoding="utf-8"?>\n'
          '<!DOCTYPE population SYSTEM "http://www.matsim.org/files/dtd/population_v6.dtd">\n')
#: v4 person attributes, which v5/v6 hold as ``<attributes>`` (MATSim's PersonUtils names and classes)
_V4_PERSON_ATTRS = {"sex": "java.lang.String", "age": "java.lang.Integer", "license": "java.lang.String",
                    "car_avail": "java.lang.String", "employed": "java.lang.Boolean"}


def format_time(s: float) -> str:
    """Seconds -> MATSim's ``HH:MM:SS`` (whole seconds, as MATSim writes them; hours go past 24)."""
    t = int(round(s))
    sign = "-" if t < 0 else ""
    t = abs(t)
    return f"{sign}{t // 3600:02d}:{t // 60 % 60:02d}:{t % 60:02d}"


def write_plans(model: Model, dep_times: dict[tuple[int, int], float], routes: dict[tuple[int, int], list[int]],
                path: Path, source_plans: Path | None = None) -> None:
    """Write ``path`` (gzip) for ``dep_times`` {(agent, leg): s} and ``routes``
    {(agent, leg): link location indices after the start link}, as returned by
    :func:`dedp_sumo.replay.sumo_outputs.learned_trips`; a leg absent from either keeps
    the model's own.  ``source_plans``: the MATSim plans the model was imported from."""
    index = {ag.id: ai for ai, ag in enumerate(model.agents)}
    with atomic_write(path, "wb") as raw:
        # mtime=0 and no file name: the same policy gives the same bytes
        with gzip.GzipFile(filename="", fileobj=raw, mode="wb", mtime=0) as gz:
            out = io.TextIOWrapper(gz, encoding="utf-8", newline="\n")
            out.write(HEADER)
            out.write("<population>\n")
            seen: set[str] = set()
            if source_plans is not None:
                for kind, el, version in _source_persons(source_plans):
                    if kind == "attributes":
                        _write_element(out, el, 1)
                        continue
                    ai = index.get(el.get("id") or "")
                    if ai is None:
                        _write_element(out, _v6_person(el) if version == 4 else el, 1)
                    elif model.agents[ai].id not in seen:
                        seen.add(model.agents[ai].id)
                        _write_agent(out, model, ai, dep_times, routes, el, version)
            for ai, ag in enumerate(model.agents):
                if ag.id not in seen:
                    _write_agent(out, model, ai, dep_times, routes, None, 6)
            out.write("</population>\n")
            out.flush()
            out.detach()


def _source_persons(path: Path) -> Iterator[tuple[str, Element, int]]:
    """The population-level ``<attributes>`` and each ``<person>`` of a MATSim plans
    file, streaming, with its version (4 for ``<plans>``, 6 for ``<population>``)."""
    version = 6
    for ev, el, depth in _stream(Path(path), frozenset()):
        if ev == "start":
            if depth == 0:
                version = 4 if el.tag == "plans" else 6
            continue
        if depth == 1 and el.tag == "person":
            yield "person", el, version
        elif depth == 1 and el.tag == "attributes" and version == 6:
            yield "attributes", el, version


def _write_element(out: IO[str], el: Element, level: int) -> None:
    el.tail = None
    text = ET.tostring(el, encoding="unicode", short_empty_elements=True)
    out.write("  " * level + text.strip() + "\n")


def _attr(name: str, value: str) -> str:
    return f" {name}={quoteattr(value)}"


def _coords(model: Model, ag: Agent, person: Element | None) -> list[tuple[str, str] | None]:
    """The input's ``x``/``y`` of each of the agent's activities (None where unknown):
    the input's activities are walked in order, and those the importer merged into
    the previous one are skipped."""
    out: list[tuple[str, str] | None] = [None] * len(ag.activities)
    plan = selected_plan(person) if person is not None else None
    if plan is None:
        return out
    src = [a for a in plan if a.tag in ("act", "activity")]
    j = 0
    for a in src:
        if j >= len(ag.activities):
            break
        act = ag.activities[j]
        if a.get("type") == act.type and a.get("link") == model.locations[act.facility].source_id:
            if a.get("x") is not None and a.get("y") is not None:
                out[j] = (a.get("x"), a.get("y"))
            j += 1
    return out


def _v4_attributes(person: Element) -> Element | None:
    """A v4 person's ``sex``, ``age``, ... as the v6 ``<attributes>`` element."""
    items = [(k, cls, person.get(k)) for k, cls in _V4_PERSON_ATTRS.items() if person.get(k) is not None]
    if not items:
        return None
    attrs = Element("attributes")
    for k, cls, v in items:
        if cls == "java.lang.Boolean":
            v = "true" if v.lower() in ("yes", "true") else "false"
        ET.SubElement(attrs, "attribute", {"name": k, "class": cls}).text = v
    return attrs


def _person_attributes(person: Element | None, version: int) -> list[str]:
    if person is None:
        return []
    attrs = _v4_attributes(person) if version == 4 else next((c for c in person if c.tag == "attributes"), None)
    if attrs is None:
        return []
    attrs.tail = None
    return ["    " + ET.tostring(attrs, encoding="unicode").strip()]


def _write_agent(out: IO[str], model: Model, ai: int, dep_times, routes, person: Element | None, version: int) -> None:
    ag = model.agents[ai]
    locs = model.locations
    link = lambda fac: locs[fac].source_id
    xy = _coords(model, ag, person)
    lines = [f"  <person{_attr('id', ag.id)}>", *_person_attributes(person, version), '    <plan selected="yes">']
    for k, act in enumerate(ag.activities):
        a = _attr("type", act.type) + _attr("link", link(act.facility))
        if xy[k] is not None:
            a += _attr("x", xy[k][0]) + _attr("y", xy[k][1])
        dep = dep_times.get((ai, k)) if k < len(ag.legs) else None
        if dep is not None:
            # the learned time replaces the plan's timing: a max_dur left beside it
            # could end the activity earlier under MATSim's minOfDurationAndEndTime
            a += _attr("end_time", format_time(dep))
        else:
            if act.end_s is not None:
                a += _attr("end_time", format_time(act.end_s))
            if act.dur_s is not None:
                a += _attr("max_dur", format_time(act.dur_s))
        lines.append(f"      <activity{a}/>")
        if k >= len(ag.legs):
            continue
        leg = ag.legs[k]
        start, end = link(act.facility), link(ag.activities[k + 1].facility)
        leg_dep = dep if dep is not None else leg.dep_s
        la = _attr("mode", leg.mode) + (_attr("dep_time", format_time(leg_dep)) if leg_dep is not None and math.isfinite(leg_dep) else "")
        r = routes.get((ai, k))
        ids = [link(i) for i in (leg.route if r is None else r)]
        # MATSim's link routes list the start link too; a leg that stays on its link is just that link
        text = " ".join(escape(x) for x in [start, *ids])
        lines.append(f"      <leg{la}>")
        lines.append(f'        <route type="links"{_attr("start_link", start)}{_attr("end_link", end)}>{text}</route>')
        lines.append("      </leg>")
    lines += ["    </plan>", "  </person>"]
    out.write("\n".join(lines) + "\n")


def _v6_person(person: Element) -> Element:
    """A v4 ``<person>`` the model does not cover, in v6 elements: ``act`` becomes
    ``activity`` (``dur`` -> ``max_dur``), person attributes go to ``<attributes>``,
    and v4 node routes are dropped (MATSim routes legs without a route itself)."""
    p = Element("person", {"id": person.get("id") or ""})
    attrs = _v4_attributes(person)
    if attrs is not None:
        p.append(attrs)
    for plan in (c for c in person if c.tag == "plan"):
        np_ = ET.SubElement(p, "plan", {k: v for k, v in plan.attrib.items() if k in ("score", "selected")})
        for c in plan:
            if c.tag in ("act", "activity"):
                a = {("max_dur" if k == "dur" else k): v for k, v in c.attrib.items()
                     if k in ("type", "x", "y", "link", "facility", "start_time", "end_time", "dur", "max_dur")}
                ET.SubElement(np_, "activity", a)
            elif c.tag == "leg":
                ET.SubElement(np_, "leg", {k: v for k, v in c.attrib.items() if k in ("mode", "dep_time", "trav_time")})
    return p

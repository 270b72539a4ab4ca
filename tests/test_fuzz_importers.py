"""Fuzzing the importers with mutated real scenario files (hypothesis).

Every target copies real files (the MATSim equil and Sioux Falls files from
``../shared/data``, the bundled SynthTown and grid scenarios, SUMO's own ``cross``
example) into a fresh folder, mutates one of them and runs
:func:`dedp_sumo.commands.import_network.import_network` on the scenario.

Mutations (one to three per input, drawn by hypothesis): byte flips, truncation,
deleted / duplicated / deeply nested elements, attribute values replaced by hostile
ones (NaN, inf, negative, huge, empty, ids of other elements, newlines, ...), deleted
attributes, injected DOCTYPEs with entities (billion laughs, external files, http
DTDs, parameter entities), gzip recompression of a plain file; gzip targets also get
their compressed bytes corrupted (flips, truncation, trailer, second member).

The property: the importer returns a model (and has written the output file) or
raises a :class:`~dedp_sumo.errors.DedpError` whose message is one line that names
a file of the scenario (and then no output file exists).  Any other exception is a
crash; running past the per-example deadline is a hang; growing the peak RSS
(VmHWM, reset before each input; tracemalloc where it cannot be reset) by more than
the bound is a memory failure.  The inputs that fuzzing found are kept below as
regression tests, with a gzip bomb and a test that memory grows only by what the
model holds.

Sizes (environment variables):

* ``DEDP_FUZZ_EXAMPLES``: inputs per target (default: each target's CI size, 684
  inputs in about 35 s on a loaded 2-core machine); ``DEDP_FUZZ_SEED``: a
  hypothesis seed (default: derandomized, so CI runs the same inputs every time);
* ``DEDP_FUZZ_DEADLINE_S`` (default 60 s) and ``DEDP_FUZZ_MEMORY_MB`` (default 256);
* ``DEDP_FUZZ_REPORT=FILE``: write the summary as JSON (atomically) when the module
  finishes, for the fault report of issue 6::

    {"format": "dedp-sumo-fuzz", "version": 1, "machine", "commit", "examples_per_target": N or "ci",
     "seed", "deadline_s", "memory_mb", "memory": how memory was measured,
     "inputs", "crashes", "hangs", "memory_failures", "message_failures", "wall_s",
     "targets": {NAME: {"mutated": file, "inputs", "imported", "errors": {ErrorName: n},
                        "crashes", "hangs", "memory_failures", "message_failures",
                        "failures": [first lines], "max_s", "max_peak_mb", "wall_s"}}}

A long run::

    DEDP_FUZZ_EXAMPLES=5000 DEDP_FUZZ_SEED=1 DEDP_FUZZ_REPORT=fuzz.json pytest tests/test_fuzz_importers.py -q -k mutated
"""
from __future__ import annotations

import contextlib
import gzip
import json
import os
import re
import signal
import tempfile
import time
import tracemalloc
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st

from dedp_sumo.atomic import atomic_write
from dedp_sumo.commands.import_network import import_network
from dedp_sumo.errors import DedpError

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data" / "matsim"
EQUIL = DATA / "equil"
SIOUX = DATA / "siouxfalls" / "Siouxfalls_network_PT.xml"
SYNTH = REPO / "networks" / "synthtown"
GRID = REPO / "networks" / "grid"


def _game_dir() -> Path | None:
    try:
        import sumo  # the eclipse-sumo wheel ships SUMO's examples
    except ImportError:
        sumo = None
    for home in (os.environ.get("SUMO_HOME"), getattr(sumo, "SUMO_HOME", None)):
        if home and (Path(home) / "tools" / "game" / "cross.sumocfg").is_file():
            return Path(home) / "tools" / "game"
    return None


GAME = _game_dir()

EXAMPLES = int(os.environ["DEDP_FUZZ_EXAMPLES"]) if os.environ.get("DEDP_FUZZ_EXAMPLES") else None
SEED = int(os.environ["DEDP_FUZZ_SEED"]) if os.environ.get("DEDP_FUZZ_SEED") else None
#: a seed import takes at most 1.5 s here; a legitimate mutant (flows run to their
#: own end of 90,000 s once the .sumocfg's end is gone: 50,000 vehicles) took 17 s on
#: a busy machine; 60 s is a hang
DEADLINE_S = float(os.environ.get("DEDP_FUZZ_DEADLINE_S", "60"))
#: the seeds' imports grow the RSS by at most ~10 MiB; three mutations can multiply
#: the input a few times, nothing legitimate comes near this
MEMORY_MB = float(os.environ.get("DEDP_FUZZ_MEMORY_MB", "256"))
REPORT = os.environ.get("DEDP_FUZZ_REPORT")
if REPORT and os.environ.get("PYTEST_XDIST_WORKER"):
    # each worker of a parallel run would write the summary of its share of the targets
    raise pytest.UsageError("DEDP_FUZZ_REPORT: the summary is one process's; run this module without -n")


# --------------------------------------------------------------------------- targets


@dataclass(frozen=True)
class Target:
    """A real scenario; ``mutated`` is the file (a key of ``files``) that is fuzzed."""

    name: str
    files: dict[str, Path | Callable[[], bytes]]  # relative name -> source file or bytes
    mutated: str
    source: str
    plans: str | None = None
    routes: tuple[str, ...] = ()
    ci_examples: int = 40
    needs: tuple[Path, ...] = ()

    def available(self) -> str | None:
        for p in self.needs:
            if not p.exists():
                return f"{p} is not here"
        return None


def _first_trips(n: int) -> Callable[[], bytes]:
    """The grid's route file cut to its first ``n`` trips (routing 7,200 trips per
    example would leave no time for many examples)."""

    def make() -> bytes:
        text = (GRID / "grid.rou.xml").read_text()
        trips = re.findall(r"^\s*<trip .*?/>\n", text, re.M)[:n]
        head = text[: text.index("<trip ")]
        return (head.rstrip() + "\n" + "".join(trips) + "</routes>\n").encode()

    return make


def _gzipped(path: Path) -> Callable[[], bytes]:
    return lambda: gzip.compress(path.read_bytes(), mtime=0)


def _targets() -> list[Target]:
    eq = {"network.xml": EQUIL / "network.xml", "plans100.xml": EQUIL / "plans100.xml"}
    need_eq = (EQUIL / "network.xml",)
    grid = {"grid.net.xml": GRID / "grid.net.xml", "grid.rou.xml": _first_trips(60), "grid.sumocfg": GRID / "grid.sumocfg"}
    synth_sumo = {"synthtown.net.xml": SYNTH / "synthtown.net.xml", "synthtown.rou.xml": SYNTH / "synthtown.rou.xml",
                  "synthtown.sumocfg": SYNTH / "synthtown.sumocfg"}
    out = [
        Target("matsim_network", eq, "network.xml", "network.xml", plans="plans100.xml", ci_examples=80, needs=need_eq),
        Target("matsim_plans_v4", eq, "plans100.xml", "network.xml", plans="plans100.xml", ci_examples=80, needs=need_eq),
        Target("matsim_plans_v6", {"network.xml": EQUIL / "network.xml", "plans.xml": EQUIL / "plans100_v6.xml"},
               "plans.xml", "network.xml", plans="plans.xml", ci_examples=80, needs=need_eq),
        Target("matsim_plans_gz", {"network.xml": EQUIL / "network.xml", "plans.xml.gz": EQUIL / "plans2000.xml.gz"},
               "plans.xml.gz", "network.xml", plans="plans.xml.gz", ci_examples=12, needs=need_eq),
        Target("matsim_config", {**eq, "config.xml": EQUIL / "config.xml"}, "config.xml", "network.xml",
               plans="plans100.xml", ci_examples=60, needs=need_eq),
        Target("siouxfalls_network", {"network.xml": SIOUX}, "network.xml", "network.xml", ci_examples=30, needs=(SIOUX,)),
        Target("synthtown_plans", {"network.xml": SYNTH / "network.xml", "plans.xml": SYNTH / "plans.xml",
                                   "config.xml": SYNTH / "config.xml"}, "plans.xml", "network.xml", plans="plans.xml",
               ci_examples=50),
        Target("synthtown_sumo_net", synth_sumo, "synthtown.net.xml", "synthtown.sumocfg", ci_examples=30),
        Target("synthtown_sumo_routes", synth_sumo, "synthtown.rou.xml", "synthtown.sumocfg", ci_examples=50),
        Target("synthtown_sumo_net_gz", {"synthtown.net.xml.gz": _gzipped(SYNTH / "synthtown.net.xml"),
                                         "synthtown.rou.xml": SYNTH / "synthtown.rou.xml"},
               "synthtown.net.xml.gz", "synthtown.net.xml.gz", routes=("synthtown.rou.xml",), ci_examples=30),
        Target("grid_net", grid, "grid.net.xml", "grid.sumocfg", ci_examples=8),
        Target("grid_routes", grid, "grid.rou.xml", "grid.sumocfg", ci_examples=12),
        Target("grid_sumocfg", grid, "grid.sumocfg", "grid.sumocfg", ci_examples=12),
    ]
    if GAME is not None:
        cross = {"cross.sumocfg": GAME / "cross.sumocfg", "input_additional.add.xml": GAME / "input_additional.add.xml",
                 **{f"cross/{n}": GAME / "cross" / n for n in ("cross.net.xml", "cross.rou.xml", "cross.tls.add.xml")}}
        for name, key, n in (("cross_sumocfg", "cross.sumocfg", 40), ("cross_net", "cross/cross.net.xml", 30),
                             ("cross_routes", "cross/cross.rou.xml", 40), ("cross_tls", "cross/cross.tls.add.xml", 40)):
            out.append(Target(name, cross, key, "cross.sumocfg", ci_examples=n))
    return out


TARGETS = {t.name: t for t in _targets()}


# --------------------------------------------------------------------------- mutations

HOSTILE_VALUES = [
    b"NaN", b"nan", b"-nan", b"inf", b"-inf", b"Infinity", b"1e308", b"-1e308", b"1e309", b"1e-320", b"-1", b"-0",
    b"0", b"0.0", b"", b" ", b"x", b"unknown_id", b"99999999999999999999999", b"1e18", b"0x1F", b"1_000",
    "\u0661\u0662".encode(), b"00:00:-1", b"-01:00:00", b"99:99:99", b"1:2:3:4", b"::", b"24:00:00:00:00",
    b"a" * 5000, b"9" * 400, b"&#10;x&#13;", b"&#9;", b"&amp;", b"&lt;&gt;", b"&#0;", "\U0001F600".encode(),
    b"true", b"no", b"car,bike", b"pt", b"walk", b"G", b"rrrr", b"y" * 300, b"exp(0)", b"exp(-1)", b"exp(nan)",
    b"triggered", b"now", b"-1e-9", b"1e-9", b"3.4.5", b"1,5", b"\xff\xfe", b"&undefined;",
]

#: attribute names the importers read, per element (SUMO and MATSim), for
#: attributes added to elements that did not have them
VOCABULARY: dict[bytes, list[bytes]] = {
    b"flow": [b"begin", b"end", b"period", b"vehsPerHour", b"probability", b"number", b"route", b"from", b"to",
              b"via", b"type", b"fromTaz", b"id"],
    b"personFlow": [b"begin", b"end", b"period", b"personsPerHour", b"probability", b"number"],
    b"vehicle": [b"depart", b"route", b"type", b"from", b"to", b"via", b"fromJunction", b"toXY", b"id"],
    b"trip": [b"depart", b"from", b"to", b"via", b"type", b"route", b"fromTaz", b"id"],
    b"route": [b"edges", b"refId", b"id", b"probability"],
    b"routeDistribution": [b"routes", b"id"],
    b"vType": [b"vClass", b"id"], b"vTypeDistribution": [b"vTypes", b"id"],
    b"stop": [b"edge", b"lane", b"busStop", b"parkingArea", b"until", b"duration"],
    b"edge": [b"function", b"from", b"to", b"id"],
    b"lane": [b"allow", b"disallow", b"speed", b"length", b"index"],
    b"connection": [b"tl", b"linkIndex", b"linkIndex2", b"fromLane", b"toLane", b"allow", b"disallow", b"from", b"to"],
    b"tlLogic": [b"offset", b"programID", b"type", b"id"],
    b"phase": [b"duration", b"minDur", b"maxDur", b"state"],
    b"junction": [b"type", b"id"],
    b"param": [b"key", b"value"],
    b"person": [b"depart", b"id"], b"personTrip": [b"from", b"to", b"busStop"], b"ride": [b"from", b"to"],
    b"act": [b"link", b"end_time", b"dur", b"max_dur", b"type"], b"activity": [b"link", b"end_time", b"max_dur", b"type"],
    b"leg": [b"mode", b"dep_time"], b"plan": [b"selected"],
    b"links": [b"capperiod", b"effectivecellsize"],
    b"link": [b"modes", b"permlanes", b"freespeed", b"capacity", b"length", b"from", b"to"],
    b"node": [b"x", b"y", b"id"],
}
_ANY_ATTR = sorted({a for v in VOCABULARY.values() for a in v} | {b"version", b"name", b"value"})

DOCTYPES = [
    b'<!DOCTYPE r [<!ENTITY a "lol"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">'
    b'<!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">]>',
    b'<!DOCTYPE r [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>',
    b'<!DOCTYPE r SYSTEM "http://127.0.0.1:9/never.dtd">',
    b'<!DOCTYPE r PUBLIC "-//x//y" "http://127.0.0.1:9/never.dtd">',
    b'<!DOCTYPE r [<!ENTITY % p SYSTEM "http://127.0.0.1:9/p.dtd"> %p;]>',
    b'<!DOCTYPE r [<!ELEMENT r ANY><!ATTLIST node id CDATA "defaulted">]>',
    b'<!DOCTYPE r [<!ENTITY e "x">]>',
]
ENTITY_REFS = [b"&c;", b"&d;", b"&xxe;", b"&e;", b"&undefined;", b"&#x110000;"]

_ATTR = re.compile(rb'\s([A-Za-z_][\w.:-]*)="([^"<]*)"')
_ANY_TAG = re.compile(rb"<(/?)([A-Za-z_][\w.:-]*)\b[^<>]*?(/?)>")


def _element_spans(data: bytes, limit: int = 4000) -> list[tuple[int, int]]:
    """(start, end) of up to ``limit`` complete elements (start tag to end tag), in
    one pass with a stack of open tags."""
    spans: list[tuple[int, int]] = []
    stack: list[tuple[bytes, int]] = []
    for t in _ANY_TAG.finditer(data):
        closing, name, empty = t.group(1), t.group(2), t.group(3)
        if empty:
            spans.append((t.start(), t.end()))
        elif not closing:
            stack.append((name, t.start()))
        else:
            while stack:
                open_name, start = stack.pop()
                if open_name == name:
                    spans.append((start, t.end()))
                    break
        if len(spans) >= limit:
            break
    return spans


def _xml_mutation(data: bytes, draw) -> tuple[str, bytes]:
    """One mutation of an XML document; returns (what was done, new bytes)."""
    kind = draw(st.sampled_from(["flip", "truncate", "delete_element", "duplicate_element", "nest", "attr_value",
                                 "attr_value", "attr_value", "attr_swap", "attr_delete", "attr_add", "attr_add", "doctype",
                                 "entity_ref",
                                 "gzip"]))
    n = len(data)
    if kind == "flip" and n:
        out = bytearray(data)
        for _ in range(draw(st.integers(1, 8))):
            i = draw(st.integers(0, n - 1))
            out[i] ^= draw(st.integers(1, 255))
        return kind, bytes(out)
    if kind == "truncate":
        return kind, data[: draw(st.integers(0, max(0, n - 1)))]
    if kind in ("delete_element", "duplicate_element", "nest"):
        spans = _element_spans(data)
        if not spans:
            return kind, data
        s, e = spans[draw(st.integers(0, len(spans) - 1))]
        if kind == "delete_element":
            return kind, data[:s] + data[e:]
        if kind == "duplicate_element":
            return kind, data[:e] + data[s:e] * draw(st.integers(1, 3)) + data[e:]
        depth = draw(st.sampled_from([2, 50, 20000]))
        return kind, data[:s] + b"<x>" * depth + data[s:e] + b"</x>" * depth + data[e:]
    attrs = list(_ATTR.finditer(data, 0, min(n, 400_000)))
    if kind in ("attr_value", "attr_swap", "attr_delete") and attrs:
        # an attribute name first, then one of its occurrences: rare attributes
        # (a flow's period, a phase's minDur) are hit as often as the ids
        by_name: dict[bytes, list[re.Match]] = {}
        for a in attrs:
            by_name.setdefault(a.group(1), []).append(a)
        names = sorted(by_name)
        occ = by_name[names[draw(st.integers(0, len(names) - 1))]]
        m = occ[draw(st.integers(0, len(occ) - 1))]
        if kind == "attr_delete":
            return kind, data[: m.start()] + data[m.end():]
        if kind == "attr_value":
            value = draw(st.sampled_from(HOSTILE_VALUES))
        else:  # an id (or value) of another element: a known but wrong reference
            value = attrs[draw(st.integers(0, len(attrs) - 1))].group(2)
        return f"{kind}:{m.group(1).decode()}", data[: m.start(2)] + value + data[m.end(2):]
    if kind == "attr_add":
        tags = [t for t, _ in zip(_ANY_TAG.finditer(data, 0, min(n, 400_000)), range(4000)) if not t.group(1)]
        if tags:
            t = tags[draw(st.integers(0, len(tags) - 1))]
            name = draw(st.sampled_from(VOCABULARY.get(t.group(2), _ANY_ATTR)))
            if draw(st.integers(0, 3)) or not attrs:
                value = draw(st.sampled_from(HOSTILE_VALUES))
            else:
                value = attrs[draw(st.integers(0, len(attrs) - 1))].group(2)
            at = t.end() - (2 if t.group(3) else 1)
            return f"attr_add:{name.decode()}", data[:at] + b" " + name + b'="' + value + b'"' + data[at:]
    if kind in ("doctype", "entity_ref"):
        dt = draw(st.sampled_from(DOCTYPES))
        decl = re.match(rb"\s*<\?xml[^>]*\?>", data)
        at = decl.end() if decl else 0
        out = data[:at] + dt + data[at:]
        if kind == "entity_ref" and attrs:
            m = attrs[draw(st.integers(0, len(attrs) - 1))]
            shift = len(dt)
            ref = draw(st.sampled_from(ENTITY_REFS))
            out = out[: m.start(2) + shift] + ref + out[m.end(2) + shift:]
        return kind, out
    if kind == "gzip":  # a gzip stream under a plain name: the reader sniffs the magic bytes
        return kind, gzip.compress(data, mtime=0)
    return "noop", data


def _gzip_mutation(raw: bytes, draw) -> tuple[str, bytes]:
    kind = draw(st.sampled_from(["flip_header", "flip_body", "flip_trailer", "truncate", "garbage", "second_member",
                                 "empty"]))
    n = len(raw)
    out = bytearray(raw)
    if kind == "flip_header":
        out[draw(st.integers(0, min(9, n - 1)))] ^= draw(st.integers(1, 255))
    elif kind == "flip_body" and n > 18:
        for _ in range(draw(st.integers(1, 4))):
            out[draw(st.integers(10, n - 9))] ^= draw(st.integers(1, 255))
    elif kind == "flip_trailer" and n > 8:
        out[draw(st.integers(n - 8, n - 1))] ^= draw(st.integers(1, 255))
    elif kind == "truncate":
        return kind, raw[: draw(st.integers(0, n - 1))]
    elif kind == "garbage":
        return kind, raw + draw(st.binary(min_size=1, max_size=64))
    elif kind == "second_member":
        return kind, raw + gzip.compress(b"<x/>", mtime=0)
    elif kind == "empty":
        return kind, b""
    return kind, bytes(out)


def mutate(target: Target, seed_bytes: bytes, draw) -> tuple[list[str], bytes]:
    ops = []
    gz = target.mutated.endswith(".gz")
    data = gzip.decompress(seed_bytes) if gz else seed_bytes
    for _ in range(draw(st.integers(1, 3))):
        what, data = _xml_mutation(data, draw)
        ops.append(what)
    if gz:
        data = gzip.compress(data, mtime=0)
        if draw(st.booleans()):
            what, data = _gzip_mutation(data, draw)
            ops.append("gz:" + what)
    return ops, data


# --------------------------------------------------------------------------- running one input


def _status_kib(field: str) -> int:
    with open("/proc/self/status") as fh:
        return int(re.search(rf"^{field}:\s+(\d+)", fh.read(), re.M).group(1))


def _can_reset_peak_rss() -> bool:
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
        _status_kib("VmHWM")
        return True
    except (OSError, AttributeError):
        return False


#: Linux lets a process reset its peak RSS (VmHWM): the measure then costs nothing
#: and includes C allocations (expat, zlib); elsewhere tracemalloc (10x slower)
RESET_RSS = _can_reset_peak_rss()


@contextlib.contextmanager
def peak_memory():
    """Yields a list that receives the peak memory growth (MiB) of the block."""
    box: list[float] = []
    if RESET_RSS:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
        base = _status_kib("VmRSS")
        try:
            yield box
        finally:
            box.append((_status_kib("VmHWM") - base) / 1024)
    else:
        tracemalloc.start()
        try:
            yield box
        finally:
            box.append(tracemalloc.get_traced_memory()[1] / 2**20)
            tracemalloc.stop()


class Hang(BaseException):
    """The per-example deadline passed (a BaseException, so no importer can swallow it)."""


@contextlib.contextmanager
def deadline(seconds: float):
    def fire(signum, frame):
        raise Hang(f"still running after {seconds:g} s")

    old = signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


@dataclass
class Tally:
    mutated: str
    inputs: int = 0
    imported: int = 0
    errors: dict[str, int] = field(default_factory=dict)
    crashes: int = 0
    hangs: int = 0
    memory_failures: int = 0
    message_failures: int = 0
    failures: list[str] = field(default_factory=list)
    max_s: float = 0.0
    max_peak_mb: float = 0.0
    wall_s: float = 0.0

    def fail(self, kind: str, text: str) -> None:
        setattr(self, kind, getattr(self, kind) + 1)
        if len(self.failures) < 20:
            self.failures.append(text.splitlines()[0] if text else kind)


SUMMARY: dict[str, Tally] = {}


def _short(text: object, n: int = 600) -> str:
    s = repr(text) if not isinstance(text, str) else text
    return s if len(s) <= n else s[: n // 2] + " [...] " + s[-n // 2:]


def _materialize(target: Target, d: Path) -> None:
    for rel, src in target.files.items():
        p = d / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(src() if callable(src) else src.read_bytes())


def run_one(target: Target, d: Path, tally: Tally, ops: list[str]) -> None:
    """Import the scenario in ``d``; record and raise on a crash, hang or memory failure."""
    out = d / "out" / "model.json"
    kwargs = {"plans": d / target.plans if target.plans else None, "routes": [d / r for r in target.routes]}
    tally.inputs += 1
    t0 = time.perf_counter()
    err: BaseException | None = None
    mem: list[float] = []
    try:
        with peak_memory() as mem, deadline(DEADLINE_S):
            import_network(d / target.source, out, **kwargs)
    except DedpError as e:
        err = e
    except Hang as e:
        tally.fail("hangs", f"hang ({e}) after {ops}")
        raise AssertionError(f"{target.name}: import hangs ({e}) after mutations {ops}") from None
    except Exception as e:  # noqa: BLE001 - anything but the tool's own errors is a crash
        tally.fail("crashes", _short(f"{type(e).__name__}: {e} after {ops}"))
        raise AssertionError(_short(f"{target.name}: crash {type(e).__name__}: {e} after mutations {ops}")) from e
    finally:
        dt = time.perf_counter() - t0
        peak = mem[0] if mem else 0.0
        tally.max_s = max(tally.max_s, dt)
        tally.max_peak_mb = max(tally.max_peak_mb, peak)
    if peak > MEMORY_MB:
        tally.fail("memory_failures", f"peak {peak:.0f} MiB after {ops}")
        raise AssertionError(f"{target.name}: peak traced memory {peak:.0f} MiB > {MEMORY_MB:g} MiB after {ops}")
    if err is None:
        tally.imported += 1
        assert out.is_file(), "import returned but wrote no model file"
        return
    name = type(err).__name__
    tally.errors[name] = tally.errors.get(name, 0) + 1
    msg = str(err)
    problems = []
    if "\n" in msg or "\r" in msg:
        problems.append("is not one line")
    if str(d) not in msg and "--" not in msg:
        problems.append("names no file of the scenario (nor an option)")
    if out.exists():
        problems.append("left an output file")
    if problems:
        tally.fail("message_failures", _short(f"{name}: {msg!r} {', '.join(problems)} after {ops}"))
        raise AssertionError(_short(f"{target.name}: {name} message {', '.join(problems)}: {msg!r} after {ops}"))


def fuzz(target: Target, examples: int) -> Tally:
    tally = SUMMARY.setdefault(target.name, Tally(target.mutated))
    src = target.files[target.mutated]
    seed_bytes = src() if callable(src) else src.read_bytes()
    t_start = time.perf_counter()

    @settings(max_examples=examples, deadline=None, database=None, derandomize=SEED is None, print_blob=True,
              phases=(Phase.explicit, Phase.generate, Phase.shrink),
              suppress_health_check=list(HealthCheck))
    @given(st.data())
    def prop(data):
        ops, mutated = mutate(target, seed_bytes, data.draw)
        with tempfile.TemporaryDirectory(prefix=f"fuzz-{target.name}-") as tmp:
            d = Path(tmp)
            _materialize(target, d)
            (d / target.mutated).write_bytes(mutated)
            run_one(target, d, tally, ops)

    if SEED is not None:
        prop = hypothesis_seed(SEED)(prop)
    try:
        prop()
    finally:
        tally.wall_s += time.perf_counter() - t_start
    return tally


# --------------------------------------------------------------------------- tests


def _where_it_ran() -> dict:
    """``machine`` and ``commit`` as every benchmark of tools/ records them."""
    import importlib.util
    import platform

    spec = importlib.util.spec_from_file_location("benchinfo", REPO / "tools" / "benchinfo.py")
    if spec is None or spec.loader is None:
        return {}
    info = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(info)
    machine = (f"{platform.system()} {platform.machine()}, {info.cpu_name()}, {os.cpu_count()} CPUs, "
               f"Python {platform.python_version()}")
    return {"machine": machine, "commit": info.commit()}


@pytest.fixture(scope="module", autouse=True)
def report():
    t0 = time.perf_counter()
    yield
    if not REPORT:
        return
    total = {k: sum(getattr(t, k) for t in SUMMARY.values())
             for k in ("inputs", "crashes", "hangs", "memory_failures", "message_failures")}
    doc = {"format": "dedp-sumo-fuzz", "version": 1, **_where_it_ran(), "examples_per_target": EXAMPLES or "ci", "seed": SEED,
           "deadline_s": DEADLINE_S, "memory_mb": MEMORY_MB,
           "memory": "peak RSS growth (VmHWM reset)" if RESET_RSS else "tracemalloc peak", **total, "wall_s": round(time.perf_counter() - t0, 1),
           "targets": {k: {**v.__dict__, "max_s": round(v.max_s, 3), "max_peak_mb": round(v.max_peak_mb, 1),
                           "wall_s": round(v.wall_s, 1)} for k, v in SUMMARY.items()}}
    with atomic_write(Path(REPORT)) as fh:
        fh.write(json.dumps(doc, indent=1) + "\n")


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_mutated_real_files_give_only_tool_errors(name):
    target = TARGETS[name]
    why = target.available()
    if why:
        pytest.skip(why)
    n = EXAMPLES or target.ci_examples
    tally = fuzz(target, n)
    # the property ran: every example was imported or refused with a tool error
    assert tally.inputs >= n
    assert tally.crashes == tally.hangs == tally.memory_failures == tally.message_failures == 0


# --------------------------------------------------------------------------- what fuzzing found
#
# Each input below is a minimised find of the fuzzer (a real file with one edit);
# before the fix it crashed (the exception named) or broke the one-line contract.

_FINDS = {
    # name: (target, regex, replacement, expected error)
    "encoding_nan (LookupError)": ("matsim_network", rb'encoding="[^"]*"', b'encoding="NaN"', "XMLFormatError"),
    "newline_in_tls_id (2-line message)": ("cross_tls", rb'<tlLogic id="0"', b'<tlLogic id="&#10;x&#13;"', "SignalProgramError"),
    "long_net_file_name (OSError)": ("grid_sumocfg", rb'value="grid.net.xml"', b'value="' + b"a" * 5000 + b'"', "InputError"),
    "min_dur_nan (ValueError writing the model)": ("cross_tls", rb'<phase duration="3" state="rryrrrrryrrr"/>',
                                                   b'<phase duration="3" minDur="NaN" state="rryrrrrryrrr"/>', "SignalProgramError"),
    "flow_number_inf (OverflowError)": ("cross_routes", rb'period="30"', b'number="inf"', "DemandError"),
    "flow_period_tiny (OverflowError)": ("cross_routes", rb'period="30"', b'period="1e-320"', "DemandError"),
    "scoring_nan (ValueError writing the model)": ("matsim_config", rb'name="performing" value="\+6"',
                                                   b'name="performing" value="NaN"', "InputError"),
    "clock_time_overflow (inf time)": ("cross_sumocfg", rb'<end value="180"/>', b'<end value="1e308:0:0:0"/>', "InputError"),
    "deep_nesting": ("synthtown_sumo_routes", rb"<routes>", b"<routes>" + b"<x>" * 5000, "XMLFormatError"),
}


@pytest.mark.parametrize("name", sorted(_FINDS))
def test_fuzzer_finds_stay_fixed(name, tmp_path):
    target_name, pattern, replacement, error = _FINDS[name]
    target = TARGETS.get(target_name)
    if target is None or target.available():
        pytest.skip(f"target {target_name} is not available here")
    _materialize(target, tmp_path)
    p = tmp_path / target.mutated
    data = p.read_bytes()
    new, n = re.subn(pattern, replacement, data, count=1)
    assert n == 1, f"{name}: the seed file changed, {pattern!r} is not in {p.name}"
    p.write_bytes(new)
    tally = Tally(target.mutated)
    run_one(target, tmp_path, tally, [name])  # raises on a crash, hang, memory or message failure
    assert tally.errors == {error: 1}, tally


def test_gzip_bomb_of_blanks_is_refused_in_bounded_memory(tmp_path):
    """200 MiB of blanks in a 200 KB gzip: one text node expat would have to hold."""
    bomb = tmp_path / "network.xml.gz"
    with gzip.open(bomb, "wb") as g:
        g.write(b'<?xml version="1.0"?><network><nodes>')
        for _ in range(200):
            g.write(b" " * 2**20)
        g.write(b"</nodes></network>")
    assert bomb.stat().st_size < 1_000_000
    target = Target("bomb", {}, "network.xml.gz", "network.xml.gz")
    tally = Tally("network.xml.gz")
    run_one(target, tmp_path, tally, ["gzip bomb"])
    assert tally.errors == {"XMLFormatError": 1}
    assert tally.max_peak_mb < 150, tally.max_peak_mb  # 64 MiB of text at most, not 200


# --------------------------------------------------------------------------- large inputs

_PEAK_CHILD = r"""
import sys
from pathlib import Path
from dedp_sumo.commands.import_network import import_network
m = import_network(Path(sys.argv[1]), Path(sys.argv[3]), routes=[Path(sys.argv[2])], trip_routing="free-flow")
with open("/proc/self/status") as fh:
    print(len(m.agents), int(fh.read().split("VmHWM:")[1].split()[0]))
"""


def _peak_import_kib(net: Path, trips: Path, out: Path) -> tuple[int, int]:
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-c", _PEAK_CHILD, str(net), str(trips), str(out)], capture_output=True,
                         text=True, timeout=600, cwd=REPO)
    assert res.returncode == 0, res.stderr[-2000:]
    agents, kib = res.stdout.split()
    return int(agents), int(kib)


@pytest.mark.skipif(not RESET_RSS, reason="needs Linux /proc (VmHWM)")
def test_import_memory_grows_only_by_what_the_model_holds(tmp_path):
    """The grid's real trips, repeated to 5,000 and 35,000: each extra trip may cost
    what the model keeps of it (0.7 KiB here: the agent, its activities and route),
    not copies of it (a list of all plans, the model's JSON tree and text: 2.5 KiB a
    trip before the import streamed)."""
    text = (GRID / "grid.rou.xml").read_text()
    pairs = re.findall(r'<trip id="[^"]*" depart="[^"]*" from="([^"]+)" to="([^"]+)"', text)
    assert len(pairs) > 7000
    peaks = {}
    for n in (5_000, 35_000):
        trips = tmp_path / f"trips{n}.xml"
        with open(trips, "w") as fh:
            fh.write("<routes>\n")
            for i in range(n):
                a, b = pairs[i % len(pairs)]
                fh.write(f'    <trip id="t{i}" depart="{3600.0 * i / n:.2f}" from="{a}" to="{b}"/>\n')
            fh.write("</routes>\n")
        agents, peaks[n] = _peak_import_kib(GRID / "grid.net.xml", trips, tmp_path / f"m{n}.json.gz")
        assert agents == n
    per_trip = (peaks[35_000] - peaks[5_000]) / 30_000
    assert per_trip < 1.5, f"{per_trip:.2f} KiB of peak RSS per extra trip"

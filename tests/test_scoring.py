"""Charypar-Nagel scoring against hand-computed values."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from dedp_sumo.importers.matsim import default_scoring, import_matsim
from dedp_sumo.model.core import ActivityParams, Scoring
from dedp_sumo.model.scoring import activity_score, performing_utility, score_agent, score_plan, zero_utility_duration_s

H = 3600.0
EQUIL = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "matsim" / "equil"
SC = default_scoring()  # equil: h 12 h; w 8 h, open 07-18, latest start 09:00; +6 / -6 / -18


def test_zero_utility_durations():
    assert zero_utility_duration_s(SC.params("h")) / H == pytest.approx(4.4146, abs=1e-4)  # 12 h / e
    assert zero_utility_duration_s(SC.params("w")) / H == pytest.approx(2.9430, abs=1e-4)  # 8 h / e
    p2 = ActivityParams("x", 8 * H, priority=2.0)
    assert zero_utility_duration_s(p2) == pytest.approx(8 * H * math.exp(-0.5))


def test_home_work_home():
    # home until 07:30, 30 min to work, work 08:00-16:00, 30 min home (arrive 16:30)
    acts = [("h", None, 7.5 * H), ("w", 8 * H, 16 * H), ("h", 16.5 * H, None)]
    s = score_plan(SC, acts, [0.5 * H, 0.5 * H])
    # work: 8 h = t_typ, so 6 * 8 * ln(8 / (8/e)) = 48
    # home wraps: 16:30 -> 07:30 + 24 h = 15 h: 6 * 12 * ln(15 e / 12) = 72 (1 + ln 1.25)
    # travel: -6 * 1 h
    expected = 48.0 + 72.0 * (1 + math.log(1.25)) - 6.0
    assert s == pytest.approx(expected, rel=1e-12)
    assert s == pytest.approx(130.0663, abs=1e-4)


def test_late_arrival():
    # arrive at work 09:30, latest start 09:00: -18 * 0.5 h; work lasts 6.5 h
    acts = [("h", None, 9.0 * H), ("w", 9.5 * H, 16 * H), ("h", 16.5 * H, None)]
    s = score_plan(SC, acts, [0.5 * H, 0.5 * H])
    work = -9.0 + 48.0 * (1 + math.log(6.5 / 8))
    home = 72.0 * (1 + math.log(16.5 / 12))  # 16:30 -> 09:00 + 24 h
    assert s == pytest.approx(work + home - 6.0, rel=1e-12)


def test_opening_and_closing_clip_performed_time():
    # arrive 06:00 (opens 07:00), leave 19:00 (closes 18:00): 11 h performed, no late penalty
    assert activity_score(SC, "w", 6 * H, 19 * H) == pytest.approx(48.0 * (1 + math.log(11 / 8)))
    # waiting costs when the config says so
    sc = Scoring(waiting=-2.0, activities=SC.activities)
    assert activity_score(sc, "w", 6 * H, 19 * H) == pytest.approx(48.0 * (1 + math.log(11 / 8)) - 2.0 * 2)


def test_activity_outside_opening_hours_is_not_performed():
    # 19:00-20:00 at work (closes 18:00): duration 0 -> linear continuation down to -6 * 8,
    # and MATSim puts the start at the departure (20:00): 11 h late
    assert activity_score(SC, "w", 19 * H, 20 * H) == pytest.approx(-48.0 - 18.0 * 11)


def test_linear_below_t0_and_continuity():
    p = SC.params("w")
    t0 = zero_utility_duration_s(p)
    assert performing_utility(SC, p, t0) == pytest.approx(0.0, abs=1e-12)
    slope = 6.0 * 8 / (t0 / H)  # utils per hour at t0
    assert performing_utility(SC, p, 2 * H) == pytest.approx(-slope * (t0 / H - 2))
    assert performing_utility(SC, p, 0.0) == pytest.approx(-48.0)
    eps = 1.0
    left = performing_utility(SC, p, t0 - eps)
    right = performing_utility(SC, p, t0 + eps)
    assert (right - left) / (2 * eps / H) == pytest.approx(slope, rel=1e-4)


def test_first_and_last_of_different_types_do_not_wrap():
    sc = Scoring(activities=(ActivityParams("h", 12 * H), ActivityParams("o", 12 * H)))
    acts = [("h", None, 8 * H), ("o", 9 * H, None)]
    s = score_plan(sc, acts, [H])
    t0 = 12 / math.e
    expected = 72 * math.log(8 / t0) + 72 * math.log(15 / t0) - 6.0  # 00-08 and 09-24
    assert s == pytest.approx(expected)


def test_early_departure_and_minimal_duration():
    sc = Scoring(early_departure=-1.0, activities=(
        ActivityParams("h", 12 * H), ActivityParams("w", 8 * H, earliest_end_s=16 * H, minimal_duration_s=7 * H)))
    # leave work at 14:00 after 6 h: 2 h early and 1 h short of the minimal duration
    assert activity_score(sc, "w", 8 * H, 14 * H) == pytest.approx(48.0 * (1 + math.log(6 / 8)) - 2.0 - 1.0)


def test_single_activity_plan_lasts_all_day():
    assert score_plan(SC, [("h", None, None)], []) == pytest.approx(72.0 * (1 + math.log(2)))


@pytest.mark.skipif(not (EQUIL / "plans100.xml").is_file(), reason=f"reference data not found at {EQUIL}")
def test_score_agent_on_equil():
    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans100.xml")
    full = score_agent(m, 1, [None, 8 * H, 16.5 * H], [7.5 * H, 16 * H, None])
    short = score_agent(m, 1, [8 * H, 16.5 * H], [7.5 * H, 16 * H])
    expected = score_plan(m, [("h", None, 7.5 * H), ("w", 8 * H, 16 * H), ("h", 16.5 * H, None)], [0.5 * H, 0.5 * H])
    assert full == short == pytest.approx(expected)
    assert expected == pytest.approx(48.0 + 72.0 * (1 + math.log(1.25)) - 6.0)
    with pytest.raises(ValueError):
        score_agent(m, 1, [8 * H], [7.5 * H])

"""The frame-level counting rule (eeball.evaluation.matching, evaluate_frames.evaluate) on
hand-made records: symmetric hits and misses, false-positive frames, the buckets."""
import math

import pytest

from eeball.evaluation import evaluate_frames as ef
from eeball.evaluation.matching import Percept, Truth, confusion, detectable, judge


def gt(visible=True, x=100.0, y=100.0, r=10.0, frac=1.0, dist=2.0):
    return {"ball_visible": visible, "ball_in_scene": True, "center": [x, y], "radius": r,
            "visible_fraction": frac, "visibility": round(frac * 4) / 4 if visible else 0.0,
            "ball_robot": [dist, 0.0]}


def no_ball():
    return {"ball_visible": False, "ball_in_scene": False, "center": [0.0, 0.0], "radius": 0.0,
            "visible_fraction": 0.0, "visibility": 0.0, "ball_robot": [math.nan, math.nan]}


def rec(g, seen=False, x=math.nan, y=math.nan, camera=0):
    return {"camera": camera, "ground_truth": g, "percept": {"seen": seen, "x": x, "y": y}}


def test_counted_ball_hit_and_miss():
    r = ef.evaluate([rec(gt(), True, 103, 104), rec(gt())])
    assert (r["positives"], r["hits"], r["misses"], r["fp_frames"]) == (2, 1, 1, 0)
    assert r["recall"] == 0.5
    missed = rec(gt())
    missed["percept"]["status"] = "no_candidates"
    assert ef.evaluate([missed, rec(gt(), True, 300, 300)])["misses_by_status"] == {"no_candidates": 1, "seen": 1}


def test_match_radius_is_max_of_radius_and_4px():
    # a 3.5 px ball: 3.9 px away is on it (4 px floor), 4.1 px away is not
    assert judge(Percept(True, 103.9, 100), Truth(gt(r=3.5))).hit
    o = judge(Percept(True, 104.1, 100), Truth(gt(r=3.5)))
    assert not o.hit and o.fp and o.miss
    # a 20 px ball: 19 px away is still on it
    assert judge(Percept(True, 119, 100), Truth(gt(r=20))).hit


def test_accept_off_a_counted_ball_is_a_miss_and_a_false_positive():
    r = ef.evaluate([rec(gt(), True, 300, 300)])
    assert (r["positives"], r["hits"], r["misses"], r["fp_frames"], r["fp_frames_with_counted_ball"]) == \
        (1, 0, 1, 1, 1)


def test_any_accept_without_a_visible_ball_is_a_false_positive():
    r = ef.evaluate([rec(no_ball(), True, 50, 50), rec(gt(visible=False), True, 100, 100), rec(no_ball())])
    assert (r["fp_frames"], r["positives"], r["tn_frames"]) == (2, 0, 1)
    assert r["recall"] is None


@pytest.mark.parametrize("small", [gt(frac=0.10), gt(r=2.0), gt(frac=0.24, r=12)])
def test_symmetric_a_ball_that_is_no_miss_is_no_hit(small):
    """Too hidden (10 %, 24 %) or too small (2 px): found, it is neither hit nor false positive;
    not found, neither miss nor true negative."""
    assert not detectable(Truth(small))
    found = ef.evaluate([rec(small, True, 100.5, 100.5)])
    missed = ef.evaluate([rec(small)])
    for r in (found, missed):
        assert (r["positives"], r["hits"], r["misses"], r["fp_frames"], r["tn_frames"]) == (0, 0, 0, 0, 0)
    assert (found["uncounted_accepts"], found["uncounted_misses"]) == (1, 0)
    assert (missed["uncounted_accepts"], missed["uncounted_misses"]) == (0, 1)


def test_accept_off_an_uncounted_ball_is_a_false_positive():
    r = ef.evaluate([rec(gt(frac=0.1), True, 300, 300)])
    assert (r["fp_frames"], r["uncounted_accepts"], r["uncounted_misses"], r["positives"]) == (1, 0, 0, 0)


def test_criterion_edges_count():
    # exactly 25 % visible and exactly 3 px count; the quantised visibility is not used when the
    # exact fraction is there (0.2 rounds to 0.25)
    assert detectable(Truth(gt(frac=0.25, r=3.0)))
    assert not detectable(Truth(gt(frac=0.2, r=10.0)))
    # a truth without visible_fraction (sim_ground_truth_t) falls back to the quantised visibility
    assert detectable(Truth({"ball_visible": True, "center": [0, 0], "radius": 5, "visibility": 0.25}))


def test_buckets():
    recs = [rec(gt(dist=0.5), True, 100, 100), rec(gt(dist=2.999)), rec(gt(dist=3.0), True, 100, 100),
            rec(gt(dist=4.5)), rec(gt(dist=7.0), True, 100, 100),
            rec(gt(frac=0.25), True, 100, 100, camera=1), rec(gt(frac=0.5), camera=1), rec(gt(frac=0.74), camera=1)]
    r = ef.evaluate(recs)
    assert list(r["recall_by_distance_m"]) == ["0-1", "1-2", "2-3", "3-4.5", "4.5-6", "6+"]
    # 2.999 m and the three at the default 2 m are in "2-3", 3.0 m in "3-4.5", 4.5 m in "4.5-6"
    assert r["balls_by_distance_m"] == {"0-1": 1, "1-2": 0, "2-3": 4, "3-4.5": 1, "4.5-6": 1, "6+": 1}
    assert r["recall_by_distance_m"]["2-3"] == 0.25 and r["recall_by_distance_m"]["3-4.5"] == 1.0
    assert r["recall_by_distance_m"]["6+"] == 1.0 and r["recall_by_distance_m"]["1-2"] is None
    assert r["recall_by_distance_m"]["4.5-6"] == 0.0
    assert r["balls_by_visibility_pct"] == {"25-50": 1, "50-75": 2, "75-100": 5}
    assert r["recall_by_visibility_pct"]["25-50"] == 1.0 and r["recall_by_visibility_pct"]["50-75"] == 0.0
    assert r["balls_by_camera"] == {"top": 5, "bottom": 3}
    assert r["recall_by_camera"]["bottom"] == round(1 / 3, 4)
    assert r["frames"] == 8 and r["positives"] == 8 and r["hits"] == 4


def test_confusion_is_the_shared_rule():
    pairs = [(Percept(True, 100, 100), Truth(gt())),                # hit
             (Percept(False), Truth(gt())),                         # miss
             (Percept(True, 300, 300), Truth(gt())),                # miss + fp
             (Percept(True, 100, 100), Truth(gt(frac=0.1))),        # uncounted accept
             (Percept(False), Truth(gt(r=2))),                      # uncounted miss
             (Percept(True, 5, 5), Truth(no_ball())),               # fp
             (Percept(False), Truth(no_ball()))]                    # tn
    c = confusion(pairs)
    assert (c["tp"], c["fn"], c["fp"], c["tn"], c["uncounted_accepts"], c["uncounted_misses"]) == (1, 2, 2, 1, 1, 1)
    assert c["positives"] == 3 and c["frames"] == 7
    assert c["recall"] == pytest.approx(1 / 3) and c["precision"] == pytest.approx(1 / 3)


def test_detector_parameters_go_into_a_copy_of_the_candidate_config(tmp_path, monkeypatch):
    """--detector KEY=VALUE: the candidate stage's config with an [parameters.EarlyExitBallDetector] section
    (the file itself untouched); a base config that has that section already is refused."""
    import tomllib
    from eeball import paths
    base = paths.config_dir() / "perception" / "candidates.toml"
    before = base.read_text()
    f = ef.detector_config({"mirrorCheck": "true", "mirrorGate": "0.45"}, tmp_path)
    cfg = tomllib.loads(f.read_text())
    assert cfg["parameters"]["EarlyExitBallDetector"] == {"mirrorCheck": True, "mirrorGate": 0.45}
    assert cfg["providers"] == tomllib.loads(before)["providers"] and base.read_text() == before
    fake = tmp_path / "root" / "config" / "perception"
    fake.mkdir(parents=True)
    (fake / "candidates.toml").write_text(before + "\n[parameters.EarlyExitBallDetector]\nlevel = 'auto'\n")
    monkeypatch.setattr(paths, "config_dir", lambda: tmp_path / "root" / "config")
    with pytest.raises(SystemExit, match="has its own"):
        ef.detector_config({"mirrorCheck": "true"}, tmp_path)
    with pytest.raises(SystemExit):
        ef.main(["--seed", "1", "--detector", "mirrorCheck"])  # not KEY=VALUE


def test_a_message_counts_by_the_exact_visible_fraction():
    """sim_ground_truth_t carries visible_fraction: a ball 10 % visible, which the quantised visibility
    shows as 0.25, does not count from the message either (the demo counts as the evaluation does)."""
    spl = pytest.importorskip("spl")
    from eeball.evaluation.matching import visible_share
    m = spl.sim_ground_truth_t()
    m.ball_visible, m.radius_px, m.visibility, m.visible_fraction = True, 6.0, 0.25, 0.1
    g = spl.sim_ground_truth_t.decode(m.encode())
    assert visible_share(g) == pytest.approx(0.1) and not detectable(g)
    m.visible_fraction = 0.3
    assert detectable(spl.sim_ground_truth_t.decode(m.encode()))

"""eeball-evaluate-sequences' track figures on hand-made records (pure counting, no rendering), and its graph
config."""
import math

from eeball.evaluation import evaluate_sequences as E

RATE = 30.0


def rec(tick, camera=0, ball=True, visible=True, seen=False, model=None, truth=(2.0, 0.0), radius=8.0):
    gt = {"ball_in_scene": ball, "ball_visible": ball and visible, "center": [100.0, 200.0], "radius": radius,
          "visibility": 1.0 if visible else 0.0, "visible_fraction": 1.0 if visible else 0.0,
          "ball_robot": list(truth)}
    p = {"seen": seen, "x": 100.0 if seen else math.nan, "y": 200.0 if seen else math.nan,
         "model": {"valid": model is not None, "x": model[0] if model else 0.0, "y": model[1] if model else 0.0}}
    return {"camera": camera, "frame_id": tick, "ground_truth": gt, "percept": p}


def test_known_share_and_error():
    seq = [rec(0, seen=True, model=(2.1, 0.0)), rec(1, model=(2.5, 0.0)), rec(2), rec(3, visible=False, model=(2.0, 0))]
    t = E.track_figures([seq], RATE)
    assert t["counted_frames"] == 3           # the hidden ball does not count
    assert t["known_share"] == round(1 / 3, 4)  # only tick 0 is within 0.3 m
    assert t["error_m_mean"] == round((0.1 + 0.5) / 2, 4)
    assert t["false_track_frames"] == 0


def test_false_track_frames():
    seq = [rec(0, ball=False, model=(1.0, 0.0)), rec(1, model=(3.5, 0.0)), rec(2, model=(2.9, 0.0)), rec(3, ball=False)]
    t = E.track_figures([seq], RATE)
    assert t["false_track_frames"] == 2       # a model without a ball, and one 1.5 m off; 0.9 m off is not


def test_reacquire_times():
    gap = round(E.REENTRY_GAP_S * RATE)
    seq = [rec(0, seen=True)]
    k = 1
    for _ in range(gap):                      # the ball out of view long enough
        seq.append(rec(k, visible=False))
        k += 1
    back = k
    seq += [rec(back), rec(back + 1), rec(back + 2, camera=1, seen=True)]   # hit in the other camera 2 ticks later
    k = back + 3
    for _ in range(3):                        # out of view briefly: not a re-entry
        seq.append(rec(k, visible=False))
        k += 1
    seq.append(rec(k, seen=True))
    k += 1
    for _ in range(gap):
        seq.append(rec(k, visible=False))
        k += 1
    seq += [rec(k), rec(k + 1)]               # back, never hit until the end: missed
    t = E.track_figures([seq], RATE)
    assert t["reacquire_ms"] == [round(1000 * 2 / RATE, 1)]
    assert t["reacquire_ms_median"] == round(1000 * 2 / RATE, 1)
    assert t["reentries"] == 2 and t["reentries_missed"] == 1


def test_graph_config(tmp_path):
    import tomllib
    f = E.graph_config({"predictionAcceptThreshold": "0.3"}, {"evidenceDecayMs": "500"}, tmp_path)
    cfg = tomllib.loads(f.read_text())
    assert cfg["parameters"]["EarlyExitBallDetector"] == {"predictionAcceptThreshold": 0.3}
    assert cfg["parameters"]["BallPredictionProvider"] == {"evidenceDecayMs": 500}
    assert "BallCandidates" in cfg["providers"]

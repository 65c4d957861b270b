"""eeball-evaluate's equal-false-positive comparison (evaluate.at_equal_fp) on hand-made scores."""
import numpy as np

from eeball.evaluation import evaluate as ev
from eeball.training import dataset as D


def test_recall_at_each_fp_budget():
    # negatives score 0.9, 0.8, 0.7 (one of them exited: never accepted), positives 0.95, 0.85, 0.75, 0.6
    label = np.array([0, 0, 0, 0, 1, 1, 1, 1])
    score = np.array([0.9, 0.8, 0.7, 0.99, 0.95, 0.85, 0.75, 0.6])
    passed = np.array([True, True, True, False, True, True, True, True])
    source = np.array([D.SOURCE_CANDIDATE] * 4 + [D.SOURCE_CANDIDATE, D.SOURCE_JITTER, D.SOURCE_CANDIDATE,
                                                  D.SOURCE_JITTER])
    r = ev.at_equal_fp(label, score, passed, source, budgets=(0, 1, 2, 3, 10))
    # 0 FP: threshold just above 0.9 -> only 0.95 accepted
    assert r["0"]["fp"] == 0 and r["0"]["recall"] == 0.25 and r["0"]["recall_candidates"] == 0.5
    assert 0.9 < r["0"]["threshold"] < 0.9 + 1e-12
    # 1 FP: just above 0.8 -> 0.95, 0.85 accepted, and the 0.9 negative
    assert r["1"]["fp"] == 1 and r["1"]["recall"] == 0.5 and r["1"]["recall_candidates"] == 0.5
    assert r["2"]["fp"] == 2 and r["2"]["recall"] == 0.75 and r["2"]["recall_candidates"] == 1.0
    # only three negatives can pass the exit: from 3 on, everything that passed is accepted
    for k in ("3", "10"):
        assert r[k]["fp"] == 3 and r[k]["recall"] == 1.0


def test_an_exited_positive_is_never_recalled():
    label = np.array([0, 1, 1])
    score = np.array([0.1, 0.99, 0.5])
    passed = np.array([True, False, True])
    source = np.full(3, D.SOURCE_JITTER)
    r = ev.at_equal_fp(label, score, passed, source, budgets=(0,))
    assert r["0"]["recall"] == 0.5 and r["0"]["recall_candidates"] is None


def test_the_markdown_report_has_the_equal_fp_table():
    label = np.array([0, 0, 1, 1])
    score = np.array([0.9, 0.3, 0.95, 0.5])
    passed = np.ones(4, bool)
    source = np.full(4, D.SOURCE_CANDIDATE)
    split = {"cnn": {}, "ee_cnn": {}, "center_error_px_mean": 0.0, "center_error_px_std": 0.0,
             "at_equal_fp": ev.at_equal_fp(label, score, passed, source, budgets=(0, 1))}
    for k in ("tp", "fp", "tn", "fn", "precision", "recall", "early_exits", "early_exit_rate"):
        split["cnn"][k] = split["ee_cnn"][k] = 0
    md = ev.markdown({"validation": split})
    assert "at equal false positives" in md
    assert "| 0 | 0.9000 | 0 | 50.00% | 50.00% |" in md  # only 0.95 above the 0.9 negative
    assert "| 1 | 0.3000 | 1 | 100.00% | 100.00% |" in md


def test_mirror_scores_follow_the_detectors_rule():
    """EarlyExitBallDetector's mirrorCheck in eeball-evaluate: from the gate on, the float32 mean of the
    patch's and the mirror image's confidence; below the gate a rejection (-1); mirrored() reverses columns."""
    import numpy as np
    from eeball.evaluation.evaluate import at_equal_fp, mirror_scores, mirrored
    conf = np.array([0.2, 0.45, 0.9, 0.7], np.float32)
    conf_m = np.array([0.99, 0.55, 0.3, 0.7000001], np.float32)
    score, looked = mirror_scores(conf, conf_m, 0.45)
    assert looked.tolist() == [False, True, True, True]
    assert score.dtype == np.float32 and score[0] == -1.0
    assert score[1] == np.float32(0.5) * (np.float32(0.45) + np.float32(0.55))
    assert score[2] == np.float32(0.6) and score[3] == np.float32(0.5) * (conf[3] + conf_m[3])
    nan_score, nan_looked = mirror_scores(np.array([np.nan], np.float32), np.array([0.9], np.float32), 0.45)
    assert not nan_looked[0] and nan_score[0] == -1.0  # a NaN confidence is never looked at again (nor accepted)
    p = np.arange(2 * 2 * 3 * 3, dtype=np.uint8).reshape(2, 2, 3, 3)
    assert (mirrored(p)[:, :, 0] == p[:, :, 2]).all() and (mirrored(mirrored(p)) == p).all()
    # a float32 score gives a float32 threshold just above the (k+1)-th negative: the same counts
    label = np.array([0, 0, 1, 1])
    r = at_equal_fp(label, np.array([0.3, 0.6, 0.61, 0.9], np.float32), np.ones(4, bool), np.zeros(4), (0, 1))
    assert r["0"]["threshold"] == float(np.nextafter(np.float32(0.6), np.float32(1))) and r["0"]["fp"] == 0
    assert r["0"]["recall"] == 1.0 and r["1"]["fp"] == 1

"""eeball.training.dataset, calibrate, metrics: labels, shard IO and the thresholds (the patch cut:
test_native.py)."""

import numpy as np
import pytest

from eeball.training import calibrate as C, dataset as D, metrics as MET


def test_label_patch_in_patch_coordinates():
    ball = {"center": (110.0, 60.0), "bbox": (100.0, 50.0, 120.0, 70.0), "radius": 10.0, "visibility": 0.75,
            "concealed": True, "visible": True}
    lab = D.label_patch(ball, 90, 40, 64)           # 64 px box -> factor 0.5
    assert lab["label"] == 1 and lab["center"] == pytest.approx((10.0, 10.0))
    assert lab["bbox"] == pytest.approx((5.0, 5.0, 15.0, 15.0))
    assert lab["visibility"] == 0.75 and lab["concealed"] == 1
    far = D.label_patch(ball, 0, 0, 32)             # centre outside: no ball, box past the patch kept
    assert far["label"] == 0 and far["center"][0] > 32
    hidden = D.label_patch(dict(ball, visible=False, visibility=0.0), 90, 40, 64)
    assert hidden["label"] == 0
    assert D.label_patch(None, 0, 0, 32)["label"] == 0


def test_coco_annotation_to_ball():
    b = D.ball_from_coco([{"bbox": [10, 20, 8, 8], "visibility": 0.6, "occluded": True}])
    assert b["center"] == (14, 24) and b["bbox"] == (10, 20, 18, 28) and b["visibility"] == 0.5
    assert b["concealed"] and b["visible"]
    assert D.ball_from_coco([]) is None


def test_shards_round_trip_with_the_schema(tmp_path):
    d = D.empty(7)
    d["label"][:3] = 1
    d["patches"][:] = np.arange(7, dtype=np.uint8)[:, None, None, None]
    d["center"][:] = 16
    D.save_split(tmp_path, "train", d, shard_size=3)
    assert len(list(tmp_path.glob("train-*.npz"))) == 3
    e = D.load_split(tmp_path, "train")
    for k, (dtype, shape, _) in D.SCHEMA.items():
        assert e[k].dtype == dtype and e[k].shape == (7, *shape)
        assert np.array_equal(e[k], d[k])
    t = D.model_targets(e)
    assert t.shape == (7, 5) and t[:3, 0].tolist() == [1, 1, 1]
    assert D.class_table(e)["ball_share"] == pytest.approx(3 / 7)


def test_acceptance_threshold_is_the_lowest_without_false_positives():
    conf = np.array([0.2, 0.7, 0.65, 0.9, 0.95, 0.3], np.float32)
    label = np.array([0, 0, 1, 1, 1, 0])
    t = C.acceptance_threshold(conf, label)
    assert 0.7 < t < 0.7 + 1e-6
    assert not ((conf >= t) & (label == 0)).any()
    assert ((conf >= t) & (label == 1)).sum() == 2


def test_exit_threshold_respects_the_recall_cost():
    rng = np.random.default_rng(0)
    n = 10000
    label = (rng.random(n) < 0.4).astype(int)
    conf = np.where(label == 1, rng.uniform(0.5, 1, n), rng.uniform(0, 0.5, n)).astype(np.float32)
    exit_conf = np.where(label == 1, rng.uniform(0.3, 1, n), rng.uniform(0, 0.6, n)).astype(np.float32)
    t, info = C.exit_threshold(exit_conf, conf, label, 0.5, max_recall_cost=0.003)
    tp = (label == 1) & (conf >= 0.5)
    lost = (tp & (exit_conf < t)).sum() / label.sum()
    assert lost <= 0.003 and info["recall_cost_points"] == pytest.approx(100 * lost)
    # the next higher threshold would cost more than allowed
    nxt = np.sort(exit_conf[tp])[(exit_conf[tp] < t).sum() + 1]
    assert (tp & (exit_conf < nxt)).sum() / label.sum() > 0.003
    assert info["exit_share"] > 0.3


def test_tables_count_the_confusion_cells_and_exits():
    label = np.array([1, 1, 1, 0, 0, 0])
    conf = np.array([0.9, 0.8, 0.1, 0.95, 0.2, 0.1])
    xy = np.array([[16, 16], [10, 10], [0, 0], [0, 0], [0, 0], [0, 0]], float)
    ctr = np.array([[16, 19], [13, 14], [5, 5], [0, 0], [0, 0], [0, 0]], float)
    exit_conf = np.array([0.9, 0.1, 0.9, 0.9, 0.1, 0.1])
    r = MET.tables(label, conf, xy, ctr, exit_conf, accept=0.5, exit_t=0.5)
    assert (r["cnn"]["tp"], r["cnn"]["fp"], r["cnn"]["tn"], r["cnn"]["fn"]) == (2, 1, 2, 1)
    assert r["cnn"]["center_error_px_mean"] == pytest.approx((3 + 5) / 2)
    e = r["ee_cnn"]
    assert (e["tp"], e["fp"], e["tn"], e["fn"], e["early_exits"]) == (1, 1, 2, 2, 3)
    assert e["recall_cost_points"] == pytest.approx(100 / 3)
    assert MET.expected_time(0.4, 5.0, 10.0) == pytest.approx(11.0)


def test_jitterable_accepts_partial_balls_at_the_border_only_up_to_half_a_radius():
    from eeball.training import build_dataset as B
    ball = {"visible": True, "visibility": 0.5, "radius": 10.0, "center": (-4.0, 100.0)}
    assert B.jitterable(ball, 640, 480)                       # centre 0.4 r left of the image
    assert not B.jitterable({**ball, "center": (-6.0, 100.0)}, 640, 480)   # 0.6 r outside
    assert not B.jitterable({**ball, "center": (100.0, 485.5)}, 640, 480)  # 0.55 r below
    assert not B.jitterable({**ball, "visible": False, "center": (100.0, 100.0)}, 640, 480)
    assert not B.jitterable({**ball, "radius": 1.0, "center": (100.0, 100.0)}, 640, 480)


def test_repeat_real_positives_repeats_only_real_ball_candidates():
    from eeball.training import train as T
    d = D.empty(5)
    d["label"][:] = [1, 0, 1, 1, 0]
    d["source"][:] = [D.SOURCE_CANDIDATE, D.SOURCE_CANDIDATE, D.SOURCE_JITTER, D.SOURCE_CANDIDATE,
                      D.SOURCE_JITTER]
    d["frame"][:] = np.arange(5)
    r = T.repeat_real_positives(d, 3)
    assert list(r["frame"]) == [0, 0, 0, 1, 2, 3, 3, 3, 4]
    assert len(r["patches"]) == 9

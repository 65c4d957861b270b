"""eeball-figures: the README's figures table is the one generated from docs/figures.json (the
check the suite runs), and the check fails on a table that was edited by hand or a file that lacks
a figure of the spec."""
import json
import shutil
from pathlib import Path

import pytest

from eeball.tools import figures as F

ROOT = Path(__file__).resolve().parents[2]


def test_readme_table_agrees_with_figures_json():
    assert F.main(["--check"]) == 0


def _copy(tmp_path):
    shutil.copy(ROOT / "README.md", tmp_path / "README.md")
    shutil.copy(ROOT / "docs" / "figures.json", tmp_path / "figures.json")
    return ["--readme-file", str(tmp_path / "README.md"), "--out", str(tmp_path / "figures.json")]


def test_check_fails_when_a_value_in_the_readme_is_edited(tmp_path):
    args = _copy(tmp_path)
    readme = tmp_path / "README.md"
    doc = json.loads((tmp_path / "figures.json").read_text())
    row = F.table(doc).splitlines()[2]
    readme.write_text(readme.read_text().replace(row, row.replace(" | ", " | 1", 1), 1))
    assert F.main(["--check", *args]) == 1
    # --readme puts the generated table back
    assert F.main(["--readme", *args]) == 0
    assert F.main(["--check", *args]) == 0


def test_check_fails_when_figures_json_lacks_a_figure_or_changed(tmp_path):
    args = _copy(tmp_path)
    path = tmp_path / "figures.json"
    doc = json.loads(path.read_text())
    first = doc["figures"][0]
    first["value"] = (first["value"] or 0) + 1
    path.write_text(json.dumps(doc))
    assert F.main(["--check", *args]) == 1          # the README still shows the old value
    doc["figures"].pop()
    path.write_text(json.dumps(doc))
    assert F.main(["--readme", *args]) == 0
    assert F.main(["--check", *args]) == 1          # the spec's last figure is missing


def test_check_fails_without_markers(tmp_path):
    args = _copy(tmp_path)
    (tmp_path / "README.md").write_text("# no table\n")
    assert F.main(["--check", *args]) == 1


def test_table_rows_and_targets():
    doc = {"figures": [
        {"id": "a", "label": "p99", "value": 3.07, "unit": "ms", "digits": 2, "target": {"op": "<=", "value": 3.0},
         "met": False, "command": "eeball-e2e-bench --json", "machine": "CPU X, 2 cores", "date": "2026-12-22"},
        {"id": "b", "label": "FP", "value": 0, "unit": "", "digits": 0, "target": {"op": "==", "value": 0},
         "met": True, "command": "a | b", "machine": "CPU X, 2 cores", "date": "2026-12-22"}]}
    rows = F.table(doc).splitlines()
    assert rows[2] == "| p99 | 3.07 ms | ≤ 3.00 ms: not met | `eeball-e2e-bench --json` | CPU X, 2 cores | 2026-12-22 |"
    assert rows[3] == "| FP | 0 | 0: met | `a \\| b` | CPU X, 2 cores | 2026-12-22 |"


def test_figures_read_from_a_step_output():
    step = F.STEP_BY_NAME["frames"]
    res = {"recall": 0.8, "fp_frames": 1, "frames": 1000,
           "balls_by_distance_m": {"0-1": 10, "1-2": 10, "2-3": 5, "3-4.5": 4, "4.5-6": 2, "6+": 1},
           "recall_by_distance_m": {"0-1": 0.9, "1-2": 0.8, "2-3": 0.6, "3-4.5": 0.5, "4.5-6": 0.5, "6+": 0.0}}
    recs = {r["id"]: r for r in F.figures_of(step, res, {}, "2026-12-22", "abc", "CPU X")}
    assert recs["frames.recall"]["value"] == pytest.approx(80.0)
    assert recs["frames.recall_0_3m"]["value"] == pytest.approx(100 * (9 + 8 + 3) / 25)
    assert recs["frames.recall_3_6m"]["value"] == pytest.approx(100 * 3 / 6)
    assert recs["frames.fp_frames"]["met"] is False and recs["frames.fp_frames"]["value"] == 1
    assert all(r["command"].startswith("eeball-evaluate-frames") for r in recs.values())
    # a figure whose key is missing is recorded with an error, not invented
    broken = {r["id"]: r for r in F.figures_of(step, {"recall": 0.5}, {}, "d", "c", "cpu")}
    assert broken["frames.fp_frames"]["value"] is None and "error" in broken["frames.fp_frames"]


def test_sequence_figures_with_an_empty_distance_bucket():
    """A distance bucket without balls has recall null: it counts for nothing, the other buckets still do."""
    step = F.STEP_BY_NAME["sequences"]
    part = {"frames": 900, "fp_frames": 0,
            "balls_by_distance_m": {"0-1": 10, "1-2": 0, "2-3": 10, "3-4.5": 0, "4.5-6": 4, "6+": 2},
            "recall_by_distance_m": {"0-1": 1.0, "1-2": None, "2-3": 0.5, "3-4.5": None, "4.5-6": 0.75, "6+": 0.0},
            "track": {"known_share": 0.98, "reacquire_ms_median": 100.0, "false_track_frames": 0}}
    res = {"with_prediction": part, "without_prediction": {**part, "track": {**part["track"], "known_share": 0.9}}}
    recs = {r["id"]: r for r in F.figures_of(step, res, {}, "2026-12-22", "abc", "CPU X")}
    assert recs["sequences.recall_0_3m"]["value"] == pytest.approx(75.0)
    assert recs["sequences.recall_3_6m"]["value"] == pytest.approx(75.0) and recs["sequences.recall_3_6m"]["met"] is False
    assert recs["sequences.known_share"]["met"] is True and recs["sequences.known_share_without"]["value"] == pytest.approx(90.0)
    assert not any("error" in r for r in recs.values())

"""eeball.training.report keeps the sections of REPORT.md it does not write."""
from eeball.training.report import keep_sections, sections


def test_sections_split_at_level_two_headings():
    parts = sections("# T\nintro\n## A\na\n### A.1\nx\n## B\nb\n")
    assert [h for h, _ in parts] == ["", "## A", "## B"]
    assert parts[1][1] == "## A\na\n### A.1\nx\n"


def test_hand_written_sections_stay_where_they_were():
    old = "# T\nold intro\n## Results\nold r\n## Frame-level evaluation\nframes\n### sub\ns\n## Training\nold t\n## Notes\nn\n"
    new = "# T\nnew intro\n## Results\nnew r\n## Training\nnew t\n"
    merged = keep_sections(new, old)
    assert merged == ("# T\nnew intro\n## Results\nnew r\n## Frame-level evaluation\nframes\n### sub\ns\n"
                      "## Training\nnew t\n## Notes\nn\n")
    # generated sections win; nothing of the old generated text is left
    assert "old r" not in merged and "old t" not in merged and "old intro" not in merged


def test_kept_sections_before_the_first_generated_one_follow_the_title():
    old = "# T\n## Mine\nm\n## Results\nold\n## Also mine\na\n"
    new = "# T\n## Results\nr"
    assert keep_sections(new, old) == "# T\n## Mine\nm\n## Results\nr\n## Also mine\na\n"


def test_nothing_to_keep_leaves_the_new_text():
    new = "# T\n## Results\nr\n"
    assert keep_sections(new, new) == new

"""`make readme`: the summary goes between the README markers and nothing else changes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from poiseuille_control.readme import END, START, fill_readme, filled

REPO = Path(__file__).resolve().parents[1]
README = f"# Title\n\nintro\n{START} (do not edit) -->\n| old | table |\n{END}\n\n## After\ntail\n"


def test_fills_between_the_markers_and_keeps_the_rest_byte_for_byte():
    new = filled(README, "| new |\n|---|\n")
    head, tail = README.split("| old | table |\n")
    assert new == head + "| new |\n|---|\n" + tail
    assert filled(new, "| new |\n|---|\n") == new  # idempotent


def test_the_repository_readme_has_the_markers():
    """`make readme` can fill the README: its markers are there once each, in order, and
    only the text between them is replaced."""
    text = (REPO / "README.md").read_text()
    new = filled(text, "FILLED\n")
    head, tail = new.split("FILLED\n")
    assert "FILLED" not in text and new.count("FILLED") == 1
    assert head.splitlines()[-1].startswith(START) and tail.startswith(END)
    assert text.startswith(head) and text.endswith(tail)


@pytest.mark.parametrize(
    "text",
    ["no markers\n", f"{END}\n{START} -->\n", f"{START} -->\n{START} -->\n{END}\n"],
    ids=["missing", "reversed", "repeated"],
)
def test_bad_markers_are_refused(text):
    with pytest.raises(ValueError, match="exactly one"):
        filled(text, "x\n")


def test_fill_readme_writes_only_on_change(tmp_path):
    readme, summary = tmp_path / "README.md", tmp_path / "summary.md"
    readme.write_text(README)
    summary.write_text("| new |\n")
    assert fill_readme(readme, summary) is True
    assert "| new |" in readme.read_text() and "| old |" not in readme.read_text()
    assert fill_readme(readme, summary) is False
    assert sorted(p.name for p in tmp_path.iterdir()) == ["README.md", "summary.md"]


@pytest.mark.parametrize(
    "files,needle",
    [
        ({"README.md": README}, "summary.md does not exist: run `make paper` first"),
        ({"README.md": "no markers\n", "summary.md": "x\n"}, "README.md: needs exactly one"),
        ({"summary.md": "x\n"}, "No such file or directory: 'README.md'"),
    ],
    ids=["no-summary", "no-markers", "no-readme"],
)
def test_command_line_errors_are_one_line_exit_2(tmp_path, files, needle):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    result = subprocess.run(
        [sys.executable, "-m", "poiseuille_control.readme", "--summary", "summary.md"],
        cwd=tmp_path, capture_output=True, text=True,
    )
    assert result.returncode == 2
    assert needle in result.stderr and len(result.stderr.strip().splitlines()) == 1

"""README's examples run as pasted: every ```python block, in order, in one namespace, from
the repository root, and the gcc line; and they leave the checkout as they found it."""

from __future__ import annotations

import re
import shutil
import subprocess
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def python_blocks(text: str) -> list[str]:
    """The ```python blocks of a Markdown text, in order."""
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def shell_line(text: str, command: str) -> str:
    """The one indented shell line of the README that starts with *command*."""
    lines = [line.strip() for line in text.splitlines()
             if line.startswith("    " + command + " ")]
    assert len(lines) == 1, lines
    return lines[0]


def _git_status() -> str | None:
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        return None
    return subprocess.run(["git", "status", "--porcelain", "--ignored", "--untracked-files=all"],
                          cwd=ROOT, capture_output=True, text=True).stdout


def _new_entries(before: str | None, after: str | None) -> set[str]:
    """Paths git lists after but not before (modified, untracked or ignored), without the
    caches a Python run writes anyway."""
    if before is None or after is None:
        return set()
    fresh = set(after.splitlines()) - set(before.splitlines())
    return {line for line in fresh if "__pycache__" not in line
            and ".pytest_cache" not in line and ".hypothesis" not in line}


def test_readme_has_the_blocks_it_had():
    blocks = python_blocks(README.read_text(encoding="utf-8"))
    assert len(blocks) == 8
    assert "symdyn.derive" in blocks[0] and "steiglitz_mcbride" in blocks[-1]


@pytest.mark.slow     # derives, checks and generates the Puma 560 (about a minute cold)
def test_readme_python_blocks_run_in_order_from_the_repository_root(monkeypatch):
    before = _git_status()
    monkeypatch.chdir(ROOT)
    monkeypatch.syspath_prepend(str(ROOT))      # what `python` from the root would find
    namespace: dict = {"__name__": "__readme__"}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # the Puma's triangle-inequality warnings
        for number, block in enumerate(python_blocks(README.read_text(encoding="utf-8")), 1):
            try:
                exec(compile(block, f"README.md python block {number}", "exec"), namespace)
            except Exception as exc:            # name the block, then fail with its error
                raise AssertionError(f"README python block {number} failed: {exc!r}") from exc
    assert namespace["result"].ok
    assert namespace["M"].shape == (100000, 6, 6)
    assert len(namespace["tf"].analog_poles) == 2
    assert _new_entries(before, _git_status()) == set()


def test_readme_gcc_line_compiles_and_leaves_no_file():
    if shutil.which("gcc") is None:
        pytest.skip("gcc is not installed")
    line = shell_line(README.read_text(encoding="utf-8"), "gcc")
    assert "-lm" not in line.split("#")[0]           # -lm does nothing with -c
    before = _git_status()
    out = subprocess.run(line, shell=True, cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stderr == ""                          # -Wall: not one warning
    assert _new_entries(before, _git_status()) == set()

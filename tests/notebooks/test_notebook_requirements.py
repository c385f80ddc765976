"""`pip install -e '.[notebooks]'` installs what the notebooks import: every module a
notebook's code imports is the standard library's, symdyn's, the repository's own (found
on the paths the notebooks add), a dependency of symdyn, or in the ``notebooks`` extra."""

from __future__ import annotations

import ast
import json
import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: Import name -> distribution name, where they differ.
DISTRIBUTIONS = {"roboticstoolbox": "roboticstoolbox-python", "IPython": "ipykernel",
                 "yaml": "pyyaml", "pinocchio": "pin"}
#: Modules of this repository the notebooks put on sys.path (tests/, benchmarks/).
REPOSITORY_MODULES = {"oracle", "generic_arms", "require_oracles"}
#: What a notebook needs through symdyn rather than by importing it: notebook 07's
#: physically consistent least squares solves with cvxpy.
INDIRECT = {"07_regressor_and_base_parameters": {"physically_consistent(": "cvxpy"}}


def _requirement_names(entries) -> set[str]:
    return {re.split(r"[<>=!\[ ;]", entry, maxsplit=1)[0].lower() for entry in entries}


def _imports(notebook: Path) -> set[str]:
    cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
    names = set()
    for cell in cells:
        if cell["cell_type"] != "code":
            continue
        source = "".join(cell["source"])
        source = "\n".join(line for line in source.splitlines()
                           if not line.lstrip().startswith(("%", "!")))
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Import):
                names |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names.add(node.module.split(".")[0])
    return names


def test_the_notebooks_extra_installs_what_the_notebooks_import():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    core = _requirement_names(project["dependencies"])
    extra = _requirement_names(project["optional-dependencies"]["notebooks"])
    assert {"nbclient", "nbformat", "ipykernel"} <= extra      # what runs them
    notebooks = sorted((ROOT / "notebooks").glob("*.ipynb"))
    assert len(notebooks) == 9
    missing = {}
    for notebook in notebooks:
        needed = {DISTRIBUTIONS.get(name, name).lower() for name in _imports(notebook)
                  if name not in sys.stdlib_module_names and name != "symdyn"
                  and name not in REPOSITORY_MODULES}
        text = notebook.read_text(encoding="utf-8")
        needed |= {dist for call, dist in INDIRECT.get(notebook.stem, {}).items()
                   if call in text}
        lacking = needed - core - extra
        if lacking:
            missing[notebook.name] = sorted(lacking)
    assert missing == {}
    assert "matplotlib" in core and "roboticstoolbox-python" in extra


def test_repository_modules_the_notebooks_import_exist():
    for name, folder in (("oracle", "tests"), ("generic_arms", "benchmarks")):
        assert (ROOT / folder / name).is_dir() or (ROOT / folder / f"{name}.py").is_file()

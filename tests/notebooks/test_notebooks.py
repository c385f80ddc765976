"""The notebooks in ``notebooks/`` run top to bottom without error, and are committed clean.

Each notebook is executed by nbclient in a fresh ``python3`` kernel (ipykernel
provides it), from the ``notebooks/`` folder, with this checkout first on the
kernel's ``PYTHONPATH``. The notebooks' key cells ``assert`` their results (the
three methods' matrices are equal, the generated C matches the sympy model, …),
so an execution error is a failed check. Needs the ``notebooks`` extra
(nbclient, nbformat, ipykernel, roboticstoolbox-python, cvxpy; matplotlib is a dependency
of symdyn) and, for ``02_puma560``, a C compiler.

Run only these with ``pytest tests/notebooks``; each takes from half a minute to about
two minutes on a loaded two-core machine.

Each test needs only what it uses: the clean-commit checks need nbformat, the executions
nbclient and the ``python3`` kernel too, and ``04_puma560_simulation`` (which compares
with the toolbox) roboticstoolbox-python; a missing one skips that test alone (a
failure under ``SYMDYN_REQUIRE_ORACLES=1``).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from require_oracles import KERNEL, oracle

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = ("01_two_link_three_ways", "02_puma560", "03_formulations_compared",
             "04_puma560_simulation", "05_irb140_model_fidelity",
             "06_identification", "07_regressor_and_base_parameters", "08_control",
             "09_optimal_motions")
#: The oracles a notebook compares with (its test is marked ``oracle`` and needs them).
NOTEBOOK_ORACLES = {"04_puma560_simulation": ("roboticstoolbox",)}
#: Longest a single cell may run (the slowest cells, notebook 03's derivations and emissions
#: of generic arms, take about a minute and a half on a loaded two-core machine).
CELL_TIMEOUT_S = 900
#: Longest a whole notebook may run: above the cell timeout, so that a hung cell is
#: reported by nbclient (which names the cell) before pytest-timeout stops the test.
NOTEBOOK_TIMEOUT_S = 2 * CELL_TIMEOUT_S
_ANSI = re.compile(r"\x1b\[[0-9;]*m")
_IMPORT = re.compile(r"^\s*(?:import|from)\s+([A-Za-z_]\w*)", re.MULTILINE)


@pytest.fixture(scope="module")
def nbformat():
    return oracle("nbformat")


@pytest.fixture(scope="module")
def nbclient():
    """nbclient, once the ``python3`` kernel is known to exist (else a skip that says how
    to get it)."""
    client = oracle("nbclient")
    oracle("ipykernel")
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        KernelSpecManager().get_kernel_spec(KERNEL)
    except NoSuchKernel:
        pytest.skip(f"no Jupyter kernel named {KERNEL!r}: install ipykernel into this "
                    f"environment (pip install -e '.[notebooks]'), which provides it; or "
                    f"register one with: python -m ipykernel install --user --name {KERNEL}")
    return client


#: The executions: those of the notebooks that compare with an oracle are marked oracle.
EXECUTIONS = [pytest.param(name, marks=[pytest.mark.oracle] if name in NOTEBOOK_ORACLES else [],
                           id=name) for name in NOTEBOOKS]


def _kernel_env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + ([env["PYTHONPATH"]]
                                                       if env.get("PYTHONPATH") else []))
    env.pop("MPLBACKEND", None)          # the notebooks use the inline (Agg) backend
    return env


def test_every_notebook_is_tested():
    found = sorted(p.stem for p in NOTEBOOK_DIR.glob("*.ipynb"))
    assert found == sorted(NOTEBOOKS)


def test_every_oracle_a_notebook_imports_is_declared(nbformat):
    """NOTEBOOK_ORACLES lists exactly the notebooks whose code imports an oracle."""
    oracles = {"roboticstoolbox", "pinocchio"}
    found = {}
    for name in NOTEBOOKS:
        nb = nbformat.read(NOTEBOOK_DIR / f"{name}.ipynb", as_version=4)
        imported = {module for cell in nb.cells if cell.cell_type == "code"
                    for module in _IMPORT.findall(cell.source)}
        if imported & oracles:
            found[name] = tuple(sorted(imported & oracles))
    assert found == NOTEBOOK_ORACLES


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_is_committed_clean(nbformat, name):
    """Outputs stripped, no execution counts, the python3 kernel, valid nbformat."""
    nb = nbformat.read(NOTEBOOK_DIR / f"{name}.ipynb", as_version=4)
    nbformat.validate(nb)
    assert nb.metadata.get("kernelspec", {}).get("name") == KERNEL
    for index, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{name}: cell {index} has outputs (strip them)"
            assert cell.execution_count is None, f"{name}: cell {index} has an execution count"


@pytest.mark.slow
@pytest.mark.timeout(NOTEBOOK_TIMEOUT_S)
@pytest.mark.parametrize("name", EXECUTIONS)
def test_notebook_executes(nbformat, nbclient, name):
    """Execute every cell; any exception (including a failed assert) fails the test."""
    for module in NOTEBOOK_ORACLES.get(name, ()):
        oracle(module)
    from nbclient.exceptions import CellExecutionError, CellTimeoutError

    nb = nbformat.read(NOTEBOOK_DIR / f"{name}.ipynb", as_version=4)
    client = nbclient.NotebookClient(nb, kernel_name=KERNEL, timeout=CELL_TIMEOUT_S,
                                     allow_errors=False,
                                     resources={"metadata": {"path": str(NOTEBOOK_DIR)}})
    try:
        client.execute(env=_kernel_env())
    except (CellExecutionError, CellTimeoutError) as exc:
        pytest.fail(f"{name}.ipynb failed:\n{_ANSI.sub('', str(exc))}", pytrace=False)

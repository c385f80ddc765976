"""symdyn.plotting: the file backend, and one clear error when matplotlib is missing."""

import builtins

import pytest

from symdyn.errors import SymdynError
from symdyn.plotting import pyplot


def test_pyplot_draws_on_the_file_backend(tmp_path):
    plt = pyplot("a test")
    assert plt.get_backend().lower() == "agg"
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    fig.savefig(tmp_path / "line.png")
    plt.close(fig)
    assert (tmp_path / "line.png").read_bytes().startswith(b"\x89PNG")


def test_missing_matplotlib_is_one_error_naming_what_needed_it(monkeypatch):
    real_import = builtins.__import__

    def no_matplotlib(name, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    with pytest.raises(SymdynError, match=r"^--plots: matplotlib is needed.*pip install "
                                          r"matplotlib"):
        pyplot("--plots")

"""matplotlib for the figures symdyn writes: the file backend, or one clear error.

Every part that draws (``symdyn plan --plots``, the model comparison's figures, the
identification plots) takes :func:`pyplot` from here, so that the backend and the
message for a missing matplotlib are chosen in one place.
"""

from __future__ import annotations

from .errors import SymdynError

__all__ = ["pyplot"]


def pyplot(purpose: str):
    """``matplotlib.pyplot`` on the non-interactive Agg backend (figures go to files).

    Parameters
    ----------
    purpose : str
        What needs the figures, for the error message (``"--plots"``).

    Raises
    ------
    SymdynError
        matplotlib is not installed; the message names *purpose* and the fix.

    Examples
    --------
    >>> plt = pyplot("this example")
    >>> plt.get_backend().lower()
    'agg'
    """
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SymdynError(f"{purpose}: matplotlib is needed, a dependency of symdyn that "
                          "is missing here: pip install matplotlib") from None
    return plt

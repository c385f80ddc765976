"""Plots of identification results: pole/zero maps and pole movement (matplotlib).

Each function returns ``{file name: bytes}`` for PNG and SVG, written by the
caller (:func:`symdyn.motors.experiment_plan.write_table`), so nothing is left half-written. The
files carry no date (deterministic metadata).
"""

from __future__ import annotations

import io

import numpy as np

from symdyn.plotting import pyplot

__all__ = ["pole_zero_map", "pole_movement", "figures"]

_META = {"png": {"Software": None}, "svg": {"Date": None}}


def _save(fig, stem: str) -> dict[str, bytes]:
    import matplotlib
    out = {}
    with matplotlib.rc_context({"svg.hashsalt": "symdyn"}):
        for kind in ("png", "svg"):
            buffer = io.BytesIO()
            fig.savefig(buffer, format=kind, dpi=110, metadata=_META[kind],
                        bbox_inches="tight")
            out[f"{stem}.{kind}"] = buffer.getvalue()
    return out


def _complex(value) -> complex:
    return complex(*value) if isinstance(value, (list, tuple)) else complex(value)


def _label(row: dict) -> str:
    if row.get("label"):
        return str(row["label"])
    q0 = ", ".join(f"{v:g}" for v in row.get("q0_deg") or [])
    return f"j{row.get('target')} q0=({q0}) T={row.get('dt')}"


def pole_zero_map(rows: list[dict], stem: str = "pole_zero_map") -> dict[str, bytes]:
    """Identified discrete poles (x) and zeros (o) of every successful row, unit circle."""
    plt = pyplot("the identification plots")

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    circle = np.exp(1j * np.linspace(0, 2 * np.pi, 400))
    ax.plot(circle.real, circle.imag, color="0.6", lw=0.8)
    colours = plt.cm.viridis(np.linspace(0, 1, max(len(rows), 2)))
    for colour, row in zip(colours, rows):
        if row.get("status") != "ok" or not row.get("poles"):
            continue
        poles = [_complex(p) for p in row.get("poles") or []]
        zeros = [_complex(z) for z in row.get("zeros") or []]
        ax.plot([p.real for p in poles], [p.imag for p in poles], "x", color=colour, ms=8,
                label=_label(row))
        ax.plot([z.real for z in zeros], [z.imag for z in zeros], "o", mfc="none",
                color=colour, ms=7)
    ax.axhline(0, color="0.85", lw=0.6)
    ax.set_xlabel("Re z")
    ax.set_ylabel("Im z")
    ax.set_title("Identified poles (x) and zeros (o), z-plane")
    ax.set_aspect("equal", adjustable="datalim")
    if len(rows) <= 12:
        ax.legend(fontsize=7, loc="best")
    out = _save(fig, stem)
    plt.close(fig)
    return out


def pole_movement(rows: list[dict], key: str, stem: str = "pole_movement"
                  ) -> dict[str, bytes]:
    """Analog poles s₁, s₂ (identified and linearised) against the varied quantity *key*.

    *key* is a row field (``dt``, ``sigma``) or ``q0_deg[k]`` / ``values_deg[k]``.
    """
    plt = pyplot("the identification plots")

    def value(row):
        if "[" in key:
            name, index = key[:-1].split("[")
            return float((row.get(name) or [])[int(index)])
        return float(row[key])

    good = sorted((r for r in rows if r.get("status") == "ok" and r.get("s1") is not None),
                  key=value)
    x = [value(r) for r in good]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for field, style, name in (("s1", "o-", "s1 identified"), ("s2", "s-", "s2 identified"),
                               ("lin_s1", "o:", "s1 linearised"),
                               ("lin_s2", "s:", "s2 linearised")):
        y = [_complex(r[field]).real if r.get(field) is not None else np.nan for r in good]
        ax.plot(x, y, style, label=name, mfc="none" if "lin" in field else None)
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel(key)
    ax.set_ylabel("analog pole s = ln(z)/T  [1/s]")
    ax.set_title("Pole movement")
    ax.legend(fontsize=8)
    out = _save(fig, stem)
    plt.close(fig)
    return out


def varied_key(rows: list[dict]) -> str | None:
    """The first input that differs between rows (what a pole-movement plot runs over)."""
    for key in ("q0_deg", "values_deg", "qd0_deg"):
        lists = [r.get(key) or [] for r in rows]
        width = max((len(v) for v in lists), default=0)
        for k in range(width):
            column = {(v[k] if k < len(v) else None) for v in lists}
            if len(column) > 1 and None not in column:
                return f"{key}[{k}]"
    for key in ("dt", "sigma", "duration"):
        if len({r.get(key) for r in rows}) > 1:
            return key
    return None


def figures(rows: list[dict]) -> dict[str, bytes]:
    """The pole/zero map and, when an input varies, the pole movement against it."""
    out = pole_zero_map(rows)
    key = varied_key(rows)
    if key is not None:
        out.update(pole_movement(rows, key))
    return out

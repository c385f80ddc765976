"""Text for a person at a terminal: robot summaries and terms sized to be read.

``symdyn robots`` prints :func:`summary_line` per robot, ``symdyn show ROBOT --info``
prints :func:`robot_info`, and ``symdyn show`` prints a term or one entry through
:func:`render_term`, which refuses (with the size of every entry) what nobody could read
on a screen instead of printing a hundred kilobytes.
"""

from __future__ import annotations

import shutil
import textwrap
from decimal import Decimal, localcontext

import sympy as sp

from symdyn.errors import SymdynError
from symdyn.program.opcount import count_ops
from symdyn.robot.spec import RobotSpec

__all__ = ["summary_line", "robot_info", "render_term", "screen_width", "MAX_LINES",
           "MAX_LATEX_CHARS", "ENTRY_OPS_LIMIT"]

#: Most lines ``show`` prints for one request (a screenful or two).
MAX_LINES = 120
#: Longest LaTeX ``show --latex`` prints.
MAX_LATEX_CHARS = 6000
#: Entries with more operations are not even laid out (their text would be far too long).
ENTRY_OPS_LIMIT = 2000

def screen_width() -> int:
    """Columns of the terminal (``COLUMNS`` if set; 100 when output is not a terminal)."""
    return max(40, shutil.get_terminal_size((100, 24)).columns)


def first_sentence(text: str) -> str:
    """The description's first sentence: up to the first ``. `` outside parentheses.

    Examples
    --------
    >>> first_sentence("Planar arm (rtb. Planar3). Synthetic data. No motors.")
    'Planar arm (rtb. Planar3)'
    """
    text = " ".join(text.split())
    depth = 0
    for k, char in enumerate(text):
        depth += {"(": 1, "[": 1, ")": -1, "]": -1}.get(char, 0)
        if char == "." and depth <= 0 and (k + 1 == len(text) or text[k + 1] == " ") \
                and k > 0 and not text[k - 1].isupper():
            return text[:k]
    return text


def _clip(text: str, width: int) -> str:
    if len(text) <= width:
        return text
    cut = text[:max(0, width - 1)].rsplit(" ", 1)[0].rstrip(",;:")
    return cut + "…"


def summary_line(spec: RobotSpec, width: int | None = None, name_width: int = 12,
                 types_width: int = 7) -> str:
    """One line: name, joints, convention, and the first sentence of the description.

    *name_width* and *types_width* are the columns of the name and the joint types
    (``symdyn robots`` passes the longest of the list, so that the columns align).

    Examples
    --------
    >>> from symdyn import load_robot
    >>> summary_line(load_robot("twolink"), width=60)
    'twolink       2 RR      standard  Planar two-link arm…'
    """
    width = width or screen_width()
    head = (f"{spec.name:<{name_width}} {spec.n:>2} {spec.joint_types:<{types_width}} "
            f"{spec.convention:<9} ")
    return head + _clip(first_sentence(spec.description), width - len(head))


def _show(value) -> str:
    """A spec value as written by people: a terminating fraction as its decimal, exactly.

    >>> _show(sp.Rational(67183, 100000)), _show(sp.Rational(1, 3)), _show(-sp.pi / 2)
    ('0.67183', '1/3', '-pi/2')
    """
    value = sp.sympify(value)
    if value.is_Rational and not value.is_Integer:
        q = int(value.q)
        for factor in (2, 5):
            while q % factor == 0:
                q //= factor
        if q == 1:
            with localcontext() as ctx:
                ctx.prec = len(str(value.p)) + len(str(value.q)) + 5
                text = f"{Decimal(int(value.p)) / Decimal(int(value.q)):f}"
            return text.rstrip("0") if "." in text else text
    return str(value)


def _short(value) -> str:
    """A value in at most about ten characters: the exact decimal when it is that short,
    else six significant digits (symbols and expressions as written).

    >>> _short(sp.Rational(4318, 10000)), _short(sp.Rational(7355220001, 10**10))
    ('0.4318', '0.735522')
    >>> _short(sp.Rational(1, 3)), _short(sp.Rational(2, 300000007)), _short(sp.Symbol("m2"))
    ('1/3', '6.66667e-09', 'm2')
    """
    value = sp.sympify(value)
    exact = _show(value)
    if len(exact) <= 10 or not value.is_number:
        return exact
    return f"{float(value):.6g}"


def _vector(values) -> str:
    return "[" + ", ".join(_short(v) for v in values) + "]"


def _table(rows) -> list[str]:
    """Rows of cells as left-aligned columns, two spaces apart."""
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]


def robot_info(spec: RobotSpec, width: int | None = None) -> str:
    """The full description of a robot: source, description, DH table (or placements), the
    mass, centre of mass and inertia of every link, motors and friction, parameters.

    Its warnings are not repeated here: loading the spec issues them.

    Examples
    --------
    >>> from symdyn import load_robot
    >>> print(robot_info(load_robot("twolink"), width=60).splitlines()[0])
    twolink: 2 joints (RR), standard DH, from symdyn/robots/twolink.yaml
    """
    width = width or screen_width()
    placed = spec.convention == "urdf"
    kind = "URDF joint placements" if placed else f"{spec.convention} DH"
    lines = [f"{spec.name}: {spec.n} joints ({spec.joint_types}), {kind}, "
             f"from {spec.source}", ""]
    lines += textwrap.wrap(spec.description or "(no description)", width) + [""]
    gravity = ", ".join(_show(g) for g in spec.gravity)
    lines.append(f"gravity [{gravity}] m/s^2 in the base frame")
    if placed:
        rows = [("link", "joint", "origin xyz / rpy (each placement)", "axis")]
    else:
        rows = [("link", "joint", "a", "alpha", "d", "theta")]
    for k, link in enumerate(spec.links, start=1):
        if placed:
            origin = "; ".join(f"[{', '.join(_show(v) for v in xyz)}] / "
                               f"[{', '.join(_show(v) for v in rpy)}]"
                               for xyz, rpy in link.origin)
            geometry = (origin, "[" + ", ".join(_show(v) for v in link.axis) + "]")
        else:
            geometry = (_show(link.a), _show(link.alpha), _show(link.d), _show(link.theta))
        rows.append((str(k), link.joint, *geometry))
    lines += _table(rows)
    lines += ["", "inertial parameters (centre of mass in link frame i; inertia about it, "
              "in link frame axes):"]
    rows = [("link", "mass (kg)", "com [x, y, z] (m)",
             "inertia [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] (kg m^2)")]
    rows += [(str(k), _short(link.mass), _vector(link.com), _vector(link.inertia))
             for k, link in enumerate(spec.links, start=1)]
    if spec.payload is not None:    # com and inertia in the tool frame
        rows.append(("payload (tool frame)", _short(spec.payload.mass),
                     _vector(spec.payload.com), _vector(spec.payload.inertia)))
    lines += _table(rows)
    if any(link.motor or link.friction for link in spec.links):
        lines += ["", "motors and friction (motor side; the joint sees G^2 Jm, G^2 B qd and "
                  "|G| Tc):"]
        rows = [("link", "Jm (kg m^2)", "G", "B (N m s/rad)", "Tc+ (N m)", "Tc- (N m)")]
        for k, link in enumerate(spec.links, start=1):
            motor = (_short(link.motor.inertia), _short(link.motor.gear)) if link.motor \
                else ("-", "-")
            friction = (_short(link.friction.viscous), *map(_short, link.friction.coulomb)) \
                if link.friction else ("-", "-", "-")
            rows.append((str(k), *motor, *friction))
        lines += _table(rows)
    if placed:                     # the DH tables of the chain, where its axes allow them
        from symdyn.robot.dh_extract import dh_tables, dh_text
        lines += [""] + dh_text(dh_tables(spec)).rstrip("\n").splitlines()
    names = ", ".join(p.name for p in spec.params) or "none"
    lines += ["", f"free parameters ({len(spec.params)}): {names}"]
    return "\n".join(lines)   # the spec's warnings are the loader's to print, once


def _entry_label(term: str, index: tuple[int, int], shape: tuple[int, int]) -> str:
    i, j = index
    return f"{term}[{i + 1},{j + 1}]" if shape[1] > 1 else f"{term}[{i + 1}]"


def _too_large(what: str, matrix: sp.Matrix, term: str, ops: dict, reason: str):
    rows, cols = matrix.shape
    sizes = []
    for i in range(rows):
        cells = [f"{ops[i, j]:>7}" for j in range(cols)]
        sizes.append(f"  row {i + 1}: " + " ".join(cells))
    pick = "--entry I,J" if cols > 1 else "--entry I"
    return SymdynError(
        f"{what} is too large to read on a screen ({reason}); operations per entry:\n"
        + "\n".join(sizes) + f"\npick one entry with {pick}, or use the generated code "
        "(symdyn generate) or the Python API (symdyn.derive)")


def render_term(matrix: sp.Matrix, term: str, *, entry: tuple[int, int] | None = None,
                latex: bool = False, width: int | None = None, what: str = "") -> str:
    """Text of a term (or of one entry) of the equations of motion, or a clear refusal.

    A matrix is printed as a matrix when it fits the screen width, else entry by entry
    (each wrapped to the width); one entry is printed as an expression, not a 1×1
    matrix. Anything longer than :data:`MAX_LINES` lines (or :data:`MAX_LATEX_CHARS`
    characters of LaTeX) is refused.

    Raises
    ------
    SymdynError
        When the text would be too long; the message lists the operations of every
        entry so that a readable one can be picked.

    Examples
    --------
    >>> q = sp.Symbol("q1")
    >>> print(render_term(sp.Matrix([[2 * sp.cos(q)]]), "G", entry=(0, 0), latex=True))
    2 \\cos{\\left(q_{1} \\right)}
    """
    width = width or screen_width()
    what = what or term
    ops = {(i, j): count_ops(matrix[i, j]).total
           for i in range(matrix.rows) for j in range(matrix.cols)}
    if entry is not None:
        expr = matrix[entry]
        label = _entry_label(term, entry, matrix.shape)
        if ops[entry] > ENTRY_OPS_LIMIT:
            raise SymdynError(f"{label} of {what} has {ops[entry]} operations, too large to "
                              "read on a screen; use the generated code (symdyn generate) "
                              "or the Python API (symdyn.derive)")
        text = sp.latex(expr) if latex else sp.pretty(expr, num_columns=width)
        lines = text.count("\n") + 1
        if (latex and len(text) > MAX_LATEX_CHARS) or (not latex and lines > MAX_LINES):
            size = f"{len(text)} characters" if latex else f"{lines} lines"
            raise SymdynError(f"{label} of {what} would print {size} (limit "
                              f"{MAX_LATEX_CHARS if latex else MAX_LINES}); use the "
                              "generated code (symdyn generate) or the Python API")
        return text
    if max(ops.values()) > ENTRY_OPS_LIMIT:
        raise _too_large(what, matrix, term, ops,
                         f"an entry has more than {ENTRY_OPS_LIMIT} operations")
    if latex:
        text = sp.latex(matrix)
        if len(text) > MAX_LATEX_CHARS:
            raise _too_large(what, matrix, term, ops, f"{len(text)} characters of LaTeX, "
                             f"limit {MAX_LATEX_CHARS}")
        return text
    text = sp.pretty(matrix, wrap_line=False)
    if max(len(line) for line in text.splitlines()) > width:
        parts = []
        for (i, j) in ops:
            body = sp.pretty(matrix[i, j], num_columns=width - 2)
            parts.append(f"{_entry_label(term, (i, j), matrix.shape)} =\n"
                         + textwrap.indent(body, "  "))
        text = "\n".join(parts)
    lines = text.count("\n") + 1
    if lines > MAX_LINES:
        raise _too_large(what, matrix, term, ops,
                         f"{lines} lines at {width} columns, limit {MAX_LINES}")
    return text

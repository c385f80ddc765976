"""The emitted derivatives of the dynamics against each method's symbolic derivatives.

:func:`symdyn.verify.equivalence.check_equivalence`, given the emitted derivative
Programs (``tau_derivatives``: ∂τ/∂q, ∂τ/∂q̇; ``qdd_derivatives``: ∂q̈/∂q, ∂q̈/∂q̇,
M⁻¹), evaluates them at its random states in its precision and compares them with
references made from each method's derivation alone:

* ∂τ/∂q and ∂τ/∂q̇ are the exact symbolic derivatives of the method's ``tau``
  (:func:`symbolic_jacobians`: symengine's ``diff`` of every entry, friction
  included), evaluated with the method's other terms by the same MPFR evaluator;
  no part of the emitted Program (nor its forward-mode accumulation) enters them;
* for ``qdd_derivatives`` the torque input is the method's own τ at the state, so
  that the method's forward dynamics returns the state's q̈ exactly, and the
  references are M⁻¹ (the method's M inverted in mpmath) and −M⁻¹·∂τ/∂q,
  −M⁻¹·∂τ/∂q̇ at that q̈ (differentiating τ(q, q̇, q̈(q, q̇, u)) = u).

The differences are relative to the largest entry (floor 1) at each state, as the
other comparisons of the check, within the same tolerance.

The cost is differentiating τ (symengine ``diff``) and evaluating the result, which grows
much faster than the method's own evaluation where τ is expanded: differentiating and
evaluating τ at five states takes 0.1–0.2 s for Kane's and Newton–Euler's nested τ on the
Puma 560 and 1.0–1.4 s on the generic 7-joint arm of ``benchmarks/generic_arms.py``, but
Lagrange's expanded τ takes 1.2 s on the Puma 560, 4.9 s on the generic 6-joint arm and
12.7 s on the 7-joint one. So a size rule, :data:`DERIVATIVE_STEPS`, decides which
methods are differentiated: those whose τ has at most that many distinct operations
(steps of its tape, :mod:`symdyn.program.tape`), and always at least the smallest; the
others are named in the report as not compared. The Programs are built
above this layer (:func:`symdyn.codegen.emission.derivative_functions`, the quick
build's construction) and handed in; this module only evaluates them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import mpmath

from symdyn.dynamics.result import Dynamics
from symdyn.dynamics.signatures import DERIVATIVE_FUNCTIONS, RESULT_ARRAYS
from symdyn.program.conversion import to_symengine
from symdyn.program.symengine_calculus import symengine_jacobian
from symdyn.program.form import Program
from symdyn.verify.high_precision import HighPrecisionEvaluator

__all__ = ['DerivativeComparison', 'DERIVATIVE_OUTPUTS', 'DERIVATIVE_STEPS', 'DERIVATIVE_STATES',
           'symbolic_jacobians', 'jacobian_values', 'compare_derivatives']


#: Largest τ (non-constant steps of its tape) that is differentiated for the references.
#: Measured (τ's steps, then seconds to differentiate it and evaluate the result at the
#: five states): Kane's and Newton–Euler's τ have 680–3575 steps on the Puma 560, UR5e,
#: iiwa14, Panda and the generic 6- and 7-joint arms (0.1–1.4 s); Lagrange's 3956 on the
#: Puma 560 (1.2 s), 3821 on the UR5e (1.3 s), 8540 on the generic 6-joint arm (4.9 s),
#: 11430 on the iiwa14 (6.1 s), 14501 on the generic 7-joint arm (12.7 s) and 18148 on
#: the Panda (9.8 s).
DERIVATIVE_STEPS = 5000

#: How many of the check's random states the derivatives are compared at (the first
#: ones): a wrong derivative Program differs at any generic state, and evaluating the
#: Programs of a 7-joint arm in 30 digits costs about 0.4 s a state.
DERIVATIVE_STATES = 5


#: The outputs of each emitted derivative function, in order.
DERIVATIVE_OUTPUTS = {name: RESULT_ARRAYS[name] for name in DERIVATIVE_FUNCTIONS}


@dataclass(frozen=True)
class DerivativeComparison:
    """Largest difference of one emitted derivative from one method's reference."""

    function: str    # "tau_derivatives" or "qdd_derivatives"
    output: str      # "dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd" or "Minv"
    method: str
    max_abs: float
    max_rel: float
    ok: bool


def symbolic_jacobians(dyn: Dynamics, memo: dict | None = None) -> list:
    """symengine expressions of ∂τ/∂q then ∂τ/∂q̇ of *dyn*, each n×n row-major.

    Exact differentiation of every entry of ``dyn.tau`` (symengine ``diff``; a
    Coulomb term's Piecewise in q̇ differentiates to 0 on either side).

    Examples
    --------
    >>> from symdyn.methods import derive
    >>> dyn = derive("twolink", "lagrange")
    >>> len(symbolic_jacobians(dyn)) == 2 * dyn.n ** 2
    True
    """
    memo = {} if memo is None else memo
    tau = to_symengine(list(dyn.tau), memo)
    q, qd = to_symengine(list(dyn.q), memo), to_symengine(list(dyn.qd), memo)
    rows = symengine_jacobian(tau, q + qd, memo={})
    n = len(q)
    return [entry for row in rows for entry in row[:n]] + \
        [entry for row in rows for entry in row[n:]]


def jacobian_values(dyn: Dynamics, variables: Sequence, samples: Sequence[dict],
                    digits: int) -> list[dict]:
    """Per state, ``dtau_dq`` and ``dtau_dqd`` (flat, row-major) of
    :func:`symbolic_jacobians`, evaluated in *digits* digits."""
    n = dyn.n
    function = HighPrecisionEvaluator(symbolic_jacobians(dyn), variables)
    out = []
    with mpmath.workdps(digits):
        for state in samples:
            values = function(state, digits)
            out.append({"dtau_dq": values[:n * n], "dtau_dqd": values[n * n:]})
    return out


def _square(values: Sequence, n: int) -> mpmath.matrix:
    matrix = mpmath.matrix(n, n)
    for k, v in enumerate(values):
        matrix[k // n, k % n] = v
    return matrix


def _flat(array) -> list:
    return [mpmath.mpf(v) for v in array.reshape(-1)]


def _entries(matrix: mpmath.matrix) -> list:
    return [matrix[i, j] for i in range(matrix.rows) for j in range(matrix.cols)]


def _worst(pairs) -> tuple[mpmath.mpf, mpmath.mpf]:
    """Largest absolute and relative (to the state's largest entry, floor 1) differences
    over ``(got, expected)`` pairs of flat lists, one pair per state."""
    worst_abs, worst_rel = mpmath.mpf(0), mpmath.mpf(0)
    for got, expected in pairs:
        diff = max((abs(x - y) for x, y in zip(got, expected)), default=mpmath.mpf(0))
        scale = max([abs(v) for v in list(got) + list(expected)] + [mpmath.mpf(1)])
        worst_abs, worst_rel = max(worst_abs, diff), max(worst_rel, diff / scale)
    return worst_abs, worst_rel


def compare_derivatives(programs: Mapping[str, Program], results: Mapping[str, list[dict]],
                        samples: Sequence[dict], n: int, digits: int, tolerance: float
                        ) -> tuple[DerivativeComparison, ...]:
    """Compare the emitted derivative *programs* with every method's references.

    Parameters
    ----------
    programs : mapping of str to Program
        ``tau_derivatives`` and, where there is forward dynamics, ``qdd_derivatives``,
        with the outputs of :data:`DERIVATIVE_OUTPUTS`.
    results : mapping of str to list of dict
        Per method, per state: the check's values, with ``M`` and ``tau`` and the
        ``dtau_dq``, ``dtau_dqd`` of :func:`symbolic_jacobians` (flat, row-major).
    samples : sequence of dict
        The states (symbol → value) the results were evaluated at.
    n : int
    digits : int
        Working precision of the evaluation.
    tolerance : float
        Largest accepted relative difference.

    Returns
    -------
    tuple of DerivativeComparison
        Per function, output and method.
    """
    with mpmath.workdps(digits):
        return _compared(programs, results, samples, n, digits, tolerance)


def _decimal(state: dict, digits: int) -> dict:
    """The state as the check's evaluator reads it: each float's shortest decimal
    (its ``repr``) in the working precision, not its binary value (they differ by
    about 1e-17, far above the tolerance)."""
    with mpmath.workprec(int(digits * 3.33) + 16):
        return {k: mpmath.mpf(repr(float(v))) for k, v in state.items()}


def _compared(programs, results, samples, n, digits, tolerance):
    out = []
    samples = [_decimal(state, digits) for state in samples]
    if "tau_derivatives" in programs:
        program = programs["tau_derivatives"]
        evaluate = program.compile(digits)
        # the emitted functions share one signature: tau_derivatives takes the torques
        # it does not read (zero here)
        unread = dict.fromkeys(program.inputs.get("tau", ()), 0)
        emitted = [evaluate({**state, **unread}) for state in samples]
        for method, values in results.items():
            for output in DERIVATIVE_OUTPUTS["tau_derivatives"]:
                worst_abs, worst_rel = _worst((_flat(got[output]), ref[output])
                                              for got, ref in zip(emitted, values))
                out.append(DerivativeComparison("tau_derivatives", output, method,
                                                float(worst_abs), float(worst_rel),
                                                ok=worst_rel <= tolerance))
    if "qdd_derivatives" in programs:
        program = programs["qdd_derivatives"]
        evaluate = program.compile(digits)
        torques = program.inputs["tau"]
        for method, values in results.items():
            pairs: dict[str, list] = {o: [] for o in DERIVATIVE_OUTPUTS["qdd_derivatives"]}
            for state, ref in zip(samples, values):
                got = evaluate({**state, **dict(zip(torques, ref["tau"]))})
                minv = mpmath.inverse(_square(ref["M"], n))
                for output, jacobian in (("dqdd_dq", "dtau_dq"), ("dqdd_dqd", "dtau_dqd")):
                    expected = -minv * _square(ref[jacobian], n)
                    pairs[output].append((_flat(got[output]), _entries(expected)))
                pairs["Minv"].append((_flat(got["Minv"]), _entries(minv)))
            for output, items in pairs.items():
                worst_abs, worst_rel = _worst(items)
                out.append(DerivativeComparison("qdd_derivatives", output, method,
                                                float(worst_abs), float(worst_rel),
                                                ok=worst_rel <= tolerance))
    return tuple(out)

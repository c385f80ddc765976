"""The printers' fast sign and precedence rules against sympy's own.

The printers read the sign of a number from its value instead of asking sympy's
assumption system (which deduces every fact of each new number); these tests hold
that every such shortcut gives what sympy gives, so the printed text is the same.
"""

import random

import pytest
import sympy as sp
from sympy.printing.precedence import precedence
from sympy.printing.str import StrPrinter

from symdyn.codegen.printed_parts import (constant_value, extracts_minus, negated_constant,
                                           negative_number, product_precedence)
from symdyn.codegen.printers import CPrinter, NumpyPrinter

x, y, z = sp.symbols("x y z", real=True)

NUMBERS = [sp.Integer(0), sp.Integer(3), sp.Integer(-3), sp.Rational(-2, 7), sp.S.Half,
           sp.S.NegativeOne, sp.Float("-0.125"), sp.Float("2.5e-17"), sp.Float("-1e30"),
           sp.Float(0.0), sp.oo, -sp.oo, sp.pi]


def _random_terms(rng, count=200):
    atoms = [x, y, z, sp.sin(x), sp.cos(y), sp.sqrt(2), sp.cos(sp.Rational(3, 10))]
    out = []
    for _ in range(count):
        factors = [rng.choice(NUMBERS[:10])] + rng.sample(atoms, rng.randint(1, 3))
        if rng.random() < 0.2:
            factors.append(rng.choice([x, y]) ** rng.choice([-2, -1, 2, sp.Rational(1, 2)]))
        term = sp.Mul(*factors)
        if rng.random() < 0.2:
            term = term + rng.choice(atoms)
        out.append(term)
    return out


@pytest.mark.parametrize("number", NUMBERS, ids=str)
def test_the_sign_of_a_number_is_sympys(number):
    if number.is_Number:
        assert negative_number(number) == bool(number.is_extended_negative)
    assert extracts_minus(number) == number.could_extract_minus_sign()


def test_minus_signs_and_precedences_of_terms_are_sympys():
    rng = random.Random(11)
    terms = _random_terms(rng) + [sp.zoo * x, -x, x - y, y - x, -2 * x * sp.sin(y)]
    for term in terms:
        assert extracts_minus(term) == term.could_extract_minus_sign(), term
        assert product_precedence(term) == precedence(term), term


@pytest.mark.parametrize("printer_class", [CPrinter, NumpyPrinter])
def test_sums_print_as_sympys_add_printer_joins_them(printer_class):
    """The join of a sum's terms is sympy's StrPrinter._print_Add in the same order."""
    rng = random.Random(13)
    terms = _random_terms(rng, 300)
    printer = printer_class({x: "x", y: "y", z: "z"})
    for _ in range(100):
        chosen = rng.sample(terms, rng.randint(2, 5))
        ours = printer._joined_terms(chosen)
        theirs = StrPrinter._print_Add(printer, sp.Add(*chosen, evaluate=False), order="none")
        assert ours == theirs, chosen


def _random_constants(rng, count=60):
    """Constant expressions as a URDF's decimal rotations make them."""
    angles = [sp.Float(rng.uniform(-3, 3), 15) for _ in range(6)]
    atoms = [f(a) for a in angles for f in (sp.sin, sp.cos)] + [sp.sqrt(2), sp.Rational(3, 7)]
    out = []
    for _ in range(count):
        product = sp.Mul(*rng.sample(atoms, rng.randint(1, 3))) * rng.choice([1, -1, 0.25])
        if rng.random() < 0.5:
            product = product + sp.Mul(*rng.sample(atoms, 2)) * rng.choice([-1, 3])
        out.append(product)
    return out


def test_the_sign_of_a_constant_is_the_sign_sympy_gives_it():
    """Where the printer reads the sign from the 30-digit double, sympy's assumptions
    (or, undecided, its 15-digit value) give the same sign."""
    for constant in _random_constants(random.Random(17)):
        if constant.is_Number:
            continue
        expected = bool(constant.is_negative or (constant.is_number and sp.N(constant) < 0))
        assert (constant_value(constant) < 0) == expected, constant


def test_a_negated_constant_has_the_negated_double():
    """The double remembered for -c is the one a fresh 30-digit evaluation of -c gives."""
    for constant in _random_constants(random.Random(19)):
        if constant.is_Number:
            continue
        negated = negated_constant(constant)
        assert negated == -constant
        assert constant_value(negated) == float(sp.N(-constant, 30)), constant

"""The compiled composition kernels (rlns/problems/cec2013_kernels.py): their own cosines
against libm, the EF8F2 shortcut for huge arguments, agreement with the organisers' code
near the optima (where every reduction branch is taken), and no compilation in a run."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from rlns.problems import cec2013_kernels as K
from rlns.problems.cec2013 import make
from tests.test_cec2013 import RELATIVE

_cos = numba.njit(lambda x: K.cos_reducible(x))
_turns = numba.njit(lambda u: K.cos_sin_turns(u))
# Measured: |cos_reducible - np.cos| <= 1.1e-16 on every range below (1 ulp of values near
# 1); cos_sin_turns against np.cos(2 pi u) <= 3.9e-16, the reference itself rounding 2 pi u
# (up to ~3.5e-16 of angle). Tolerances: twice those.
COS_ABS = 2.3e-16
TURNS_ABS = 8e-16
# Near the optima the values are small and the reference's own Weierstrass (cos of
# arguments up to ~1e12 rad, rounded to ~1e-4 rad, weighted 0.5^20) errs by ~1e-9
# absolute: measured beyond RELATIVE |F| by up to 9.1e-10 here and 9.8e-10 for the numpy
# formulation these kernels replaced. Floor: twice that.
NEAR_FLOOR = 2e-9


@pytest.mark.parametrize("bound", [1.0, 4.0, 3000.0, 1e7, K.REDUCIBLE])
def test_cos_matches_libm_up_to_the_reducible_bound(bound):
    x = np.random.default_rng(int(np.log2(bound)) + 1).uniform(-bound, bound, 4000)
    x = np.concatenate([x, [0.0, -0.0, 5e-324, np.pi / 4, np.pi / 2, 3 * np.pi / 4, bound]])
    got = np.array([_cos(v) for v in x])
    assert np.abs(got - np.cos(x)).max() <= COS_ABS


def test_cos_sin_turns_every_quadrant():
    u = np.concatenate([np.random.default_rng(5).uniform(-0.5, 0.5, 4000), np.arange(-4, 5) / 8])
    got = np.array([_turns(v) for v in u])
    assert np.abs(got[:, 0] - np.cos(2 * np.pi * u)).max() <= TURNS_ABS
    assert np.abs(got[:, 1] - np.sin(2 * np.pi * u)).max() <= TURNS_ABS


def test_ef8f2_term_beyond_the_bound_ignores_the_cosine():
    """The kernel drops cos(F2) once F2 > REDUCIBLE: 1 + F2^2 / 4000 - c must then equal
    fl(F2^2 / 4000) for every |c| <= 1 (a lower bound would fail here)."""
    s = np.concatenate([[K.REDUCIBLE], np.random.default_rng(7).uniform(K.REDUCIBLE, 1e15, 2000)])
    y = s**2 / 4000.0
    for c in (-1.0, 0.0, 1.0):
        assert np.array_equal(1.0 + y - c, y)
    assert np.array_equal(1.0 + y - np.cos(s), y)


@pytest.mark.parametrize("number", range(11, 21))
def test_values_near_the_optima_match_reference(cec2013_data_dir, cec2013_reference, number):
    """Blurred component optima: small offsets (z of every size, F2 below and above the
    bound, Griewank and Weierstrass arguments of every quadrant)."""
    Reference, _ = cec2013_reference
    ref, p = Reference(number), make(number, cec2013_data_dir)
    rng = np.random.default_rng(200 + number)
    O = p.composition.O  # noqa: E741 (the organisers' name of the optima)
    X = np.concatenate([O[rng.integers(len(O), size=100)] + scale * rng.standard_normal((100, p.dim))
                        for scale in (1e-6, 1e-3, 1e-2, 1e-1, 1.0)])  # fmt: skip
    X = np.clip(X, p.lower, p.upper)
    expected = -np.array([ref.evaluate(x) for x in X])
    assert np.all(np.abs(p.evaluate(X) - expected) <= RELATIVE * np.abs(expected) + NEAR_FLOOR)


def test_no_compilation_after_make(cec2013_data_dir):
    """make() evaluates the optima (compiling or loading the kernel); any input a run
    passes (a slice, a transposed copy, integers, one row) then reuses that one version."""
    p = make(20, cec2013_data_dir)
    K.warm()
    compiled = len(K.composition.signatures)
    X = p.sample_uniform(30, np.random.default_rng(0))
    for Y in (X[::2], np.asfortranarray(X), X.astype(int), X[:1], X[:0]):
        p.evaluate(Y)
    assert len(K.composition.signatures) == compiled

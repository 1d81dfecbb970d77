"""CEC 2013 niching suite F1-F20 (rlns/problems/cec2013.py) against the organisers' own
Python code (maximisation, one point per call; imported here only, as an independent
reference), on the official optima, and on broken copies of the data."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from rlns.config.validation import validate
from rlns.errors import ConfigError, DataError
from rlns.metrics import cec2013_count
from rlns.problems.cec2013 import FUNCTIONS, make
from rlns.cli.run import CONF_DIR

POINTS = 1000
# Relative agreement with the reference; the absolute floor only matters for values
# within 1e-3 of zero. Measured: F1-F10 agree to <= 1.2e-15, F11-F20 to <= 3e-11 (the
# compositions sum in another order and reduce the Weierstrass angles differently).
RELATIVE = 1e-9
FLOOR = 1e-12
ACCURACIES = (1e-1, 1e-2, 1e-3, 1e-4, 1e-5)


@pytest.fixture(scope="module")
def problems(cec2013_data_dir):
    return {k: make(k, cec2013_data_dir) for k in FUNCTIONS}


@pytest.mark.parametrize("number", FUNCTIONS)
def test_suite_facts_match_reference(problems, cec2013_reference, number):
    Reference, _ = cec2013_reference
    ref, p = Reference(number), problems[number]
    assert p.name == f"cec2013_f{number}"
    assert p.dim == ref.get_dimension()
    assert p.f_star == -ref.get_fitness_goptima()
    assert p.niche_radius == ref.get_rho()
    assert p.max_evaluations == ref.get_maxfes()
    assert len(p.global_optima) == ref.get_no_goptima()
    assert p.lower.tolist() == [ref.get_lbound(i) for i in range(p.dim)]
    assert p.upper.tolist() == [ref.get_ubound(i) for i in range(p.dim)]
    assert p.instance["kind"] == "official" and len(p.instance["sha256"]) == 64


@pytest.mark.parametrize("number", FUNCTIONS)
def test_values_match_reference(problems, cec2013_reference, number):
    Reference, _ = cec2013_reference
    ref, p = Reference(number), problems[number]
    X = p.sample_uniform(POINTS, np.random.default_rng(number))
    expected = -np.array([ref.evaluate(x) for x in X])
    got = p.evaluate(X)
    assert np.all(np.abs(got - expected) <= RELATIVE * np.abs(expected) + FLOOR)


@pytest.mark.parametrize("number", FUNCTIONS)
def test_listed_optima_reach_fopt(problems, cec2013_reference, number):
    Reference, _ = cec2013_reference
    ref, p = Reference(number), problems[number]
    assert np.abs(p.evaluate(p.global_optima) - p.f_star).max() <= 1e-6
    assert max(abs(ref.evaluate(x) - ref.get_fitness_goptima()) for x in p.global_optima) <= 1e-6
    # distinct optima, at least one niche radius apart (else the count could not reach them all)
    d = np.linalg.norm(p.global_optima[:, None] - p.global_optima[None], axis=2)
    assert np.all(d[np.triu_indices(len(d), 1)] > p.niche_radius)


def _populations(p, rng):
    """Uniform points, then optima blurred at several scales (to reach every accuracy)."""
    yield p.sample_uniform(150, rng)
    for scale in (1e-1, 1e-2, 1e-3, 1e-4):
        X = p.global_optima[rng.integers(len(p.global_optima), size=120)]
        yield np.clip(X + scale * (p.upper - p.lower) * rng.standard_normal(X.shape) / 100, p.lower, p.upper)


@pytest.mark.parametrize("number", FUNCTIONS)
def test_count_matches_reference(problems, cec2013_reference, number):
    Reference, how_many_goptima = cec2013_reference
    ref, p = Reference(number), problems[number]
    rng = np.random.default_rng(100 + number)
    seen = set()
    for X in _populations(p, rng):
        for accuracy in ACCURACIES:
            count = cec2013_count(X, p.evaluate(X), p, accuracy)
            assert count == how_many_goptima(X, ref, accuracy)[0]
            seen.add(count)
    assert len(seen) > 1  # the populations exercise more than one count


def test_a_seed_exactly_the_accuracy_away_is_counted_as_by_the_reference(problems, cec2013_reference):
    """The organisers count a seed with |f - f*| <= accuracy: on F1 (200 - 80 x on [0, 2.5])
    x = 2**-10 is 0.078125 = 80 * 2**-10 below the optimum, exactly in binary, and x = 30
    is the other optimum; at accuracy 0.078125 both count (``<`` would count one)."""
    Reference, how_many_goptima = cec2013_reference
    ref, p = Reference(1), problems[1]
    boundary = 2.0**-10
    accuracy = 80 * boundary
    X = np.array([[boundary], [30.0]])
    assert ref.evaluate(X[0]) == ref.get_fitness_goptima() - accuracy  # the premise, exactly
    assert p.evaluate(X)[0] == p.f_star + accuracy
    assert how_many_goptima(X, ref, accuracy)[0] == 2
    assert cec2013_count(X, p.evaluate(X), p, accuracy) == 2
    below = np.nextafter(accuracy, 0.0)  # just under it the boundary seed is out, in both
    assert how_many_goptima(X, ref, below)[0] == cec2013_count(X, p.evaluate(X), p, below) == 1


@pytest.mark.parametrize("number", [1, 6, 11, 20])
def test_count_matches_reference_on_final_populations(problems, cec2013_reference, number):
    from rlns.algorithms.cde import CDE
    from rlns.optimize import minimize

    Reference, how_many_goptima = cec2013_reference
    ref, p = Reference(number), problems[number]
    res = minimize(CDE(), p, population=100, iterations=60, seed=number)
    for accuracy in ACCURACIES:
        assert cec2013_count(res.X, res.f, p, accuracy) == how_many_goptima(res.X, ref, accuracy)[0]


def test_evaluate_rejects_wrong_shape(problems):
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        problems[14].evaluate(np.zeros((4, 2)))


@pytest.mark.parametrize("bad", [0, 21, -1, 2.5, "6", True])
def test_unknown_function_names_the_field(cec2013_data_dir, bad):
    with pytest.raises(ConfigError, match=r"problem\.function.*1\.\.20"):
        make(bad, cec2013_data_dir)


def test_no_data_configured(monkeypatch):
    monkeypatch.delenv("RLNS_CEC2013_DATA", raising=False)
    with pytest.raises(ConfigError, match=r"problem\.data_dir.*RLNS_CEC2013_DATA"):
        make(6)


def test_parent_folder_accepted(cec2013_data_dir):
    assert make(11, cec2013_data_dir.parent).instance["sha256"] == make(11, cec2013_data_dir).instance["sha256"]


def _broken(src, tmp_path, name, content):
    dst = tmp_path / "data"
    shutil.copytree(src, dst)
    target = dst / name
    target.chmod(0o644)
    if content is None:
        target.unlink()
    else:
        target.write_text(content)
    return dst


@pytest.mark.parametrize(
    ("number", "name", "content", "words"),
    [
        (6, "F6_2D_opt.dat", None, "file missing"),
        (6, "F6_2D_opt.dat", "0 0\n", "needs 18 rows, found 1"),
        (4, "F4_opt.dat", "3 2\n3 2\n3 2\n3 two\n", "non-numeric"),
        (4, "F4_opt.dat", "3 2\n3 2\n3 2\n3 2.5\n", "miss f_star"),
        (11, "optima.dat", "1 2\n3 4\n", "needs 6 rows, found 2"),
        (20, "optima.dat", "1 2 3\n" * 10, "needs 20 numbers, found 3"),
        (18, "CF3_M_D10.dat", "1 0 0 0 0 0 0 0 0 0\n" * 12, "needs 60 rows, found 12"),
    ],
)
def test_broken_data_names_the_file(cec2013_data_dir, tmp_path, number, name, content, words):
    folder = _broken(cec2013_data_dir, tmp_path, name, content)
    with pytest.raises(DataError, match=words) as err:
        make(number, folder)
    assert name in str(err.value)


def test_one_config_for_the_suite(cec2013_data_dir):
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["problem=cec2013", "problem.function=6"])
    v = validate(cfg)
    assert v.problem.name == "cec2013_f6" and v.problem.max_evaluations == 200_000

"""Rows true to their population (issue 40, item 9): ``final_f[i]`` is the value of
``final_X[i]`` for every algorithm of the catalogue. A run's last step may be cut by the
evaluation budget (rlns.objective): the points it left unevaluated are not in the row.
The budget, 2517 evaluations of a 20-point (or 41-point) population, cuts a step of every
method that runs to it; before, RS-CMSA-ESII (7 of its 12 points, seed 0) and the relay
stored ``+inf`` for points of their last sample that the budget left unevaluated."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest

from rlns import catalogue
from rlns.objective import Objective
from tests.test_runner import compose_cfg, run, run_files

BUDGET = ["budget.iterations=null", "budget.evaluations=2517", "seeds=1", "runner.workers=1"]


@pytest.mark.parametrize("name", catalogue.algorithm_names())
def test_every_stored_value_is_the_value_of_its_point(tmp_path, name):
    population = max(20, catalogue.get_algorithm(name).min_population())  # EO-RLNS: 41
    run(compose_cfg(tmp_path, f"algorithm={name}", f"budget.population={population}", *BUDGET))
    (path,) = run_files(tmp_path)
    row = pq.read_table(path).to_pylist()[0]
    X, f = np.array(row["final_X"]).reshape(-1, row["dim"]), np.array(row["final_f"])
    assert len(f) == len(X) > 0 and row["evaluations"] <= 2517  # HillVallEA, RS-CMSA may end their own run sooner
    again = catalogue.get_problem("himmelblau").evaluate(X)
    # re-evaluated in one batch, where the run evaluated them in others: an analytic
    # function of numpy's elementwise operations gives the same bits (measured: 0 of 18
    # runs differ), so the values are compared exactly
    np.testing.assert_array_equal(f, again)


def test_a_point_left_unevaluated_is_told_from_an_evaluated_infinite_one():
    problem = catalogue.get_problem("faulty_sphere")
    objective = Objective(problem, max_evaluations=3)
    X = np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6], [0.7, 0.8]])
    f = objective(X)
    assert np.isinf(f[3]) and objective.evaluations == 3
    assert objective.evaluated(X, f).tolist() == [True, True, True, False]
    f_seen = f.copy()
    f_seen[0] = np.inf  # an evaluated point whose value was non-finite keeps its +inf
    assert objective.evaluated(X, f_seen).tolist() == [True, True, True, False]
    assert objective.evaluated(X[::-1], f[::-1]).tolist() == [False, True, True, True]

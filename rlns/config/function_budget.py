"""The default budget of a user's function: ``find_optima``'s (rlns.find.optima) and ``rlns-run
problem=function``'s without a ``budget.*`` (rlns.config.validation)."""

EVALUATIONS_PER_DIM = 10_000  # default max_evaluations = this x dimension
POPULATION_RULE = 200  # default population = algorithm budget // this (at least its minimum)

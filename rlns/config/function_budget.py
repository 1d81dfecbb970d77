"""The default budget of a user's function: one search's (``rlns-run problem=function``
without a ``budget.*``, rlns.config.validation; ``find_optima`` runs replicates on twice it,
rlns.find.optima)."""

SEARCH_EVALUATIONS_PER_DIM = 10_000  # one search's default max_evaluations = this x dimension
POPULATION_RULE = 200  # default population = algorithm budget // this (at least its minimum)

"""The run configuration: :mod:`.settings` the schema (every default of a run's own settings),
:mod:`.validation` its validation (ranges, the problem and the algorithm built once),
:mod:`.function_budget` the default budget of a user's function. The catalogue of entries is
:mod:`rlns.catalogue`, the plug-ins :mod:`rlns.plugins`.

Empty on purpose: ``rlns-run --help`` imports only what it reads.
"""

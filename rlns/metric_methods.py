"""How optima are counted (``metrics.method``, docs/metrics.md): the names only, without numpy,
so that the run schema (rlns.config.validation.settings, read by ``rlns-run --help``) stays light;
the counting itself is rlns.metrics."""

METHODS = ("paper", "cec2013")

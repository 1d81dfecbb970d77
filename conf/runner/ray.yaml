# One Ray task per run (pip install -e '.[ray]'); docs/scaling.md.
# rlns-run runner=ray runner.address=HOST:PORT   (null starts a local Ray instance)
# runner.workers is unused (Ray schedules one CPU per run); a run whose worker died is
# retried runner.max_retries times (default 3), its file written once; runner.results_dir
# must be a path every Ray worker can write (shared filesystem). Defaults: Runner in rlns/config/validation.py.
backend: ray

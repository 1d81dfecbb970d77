"""The run pipeline (``rlns-run``'s work, docs/results.md): :mod:`.experiment` one cell's
runs (identity, resume, rows), :mod:`.campaign` many cells, :mod:`.executors` where they
run, :mod:`.results` the result files, :mod:`.code_identity` which code made a row,
:mod:`.warmup` the compiled kernels, :mod:`.platform` the machine recorded with a row,
:mod:`.exit_codes` the statuses the commands share.
"""

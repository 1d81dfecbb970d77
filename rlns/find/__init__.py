"""find_optima: every distinct minimum of a user's function (docs/find_optima.md).

The call is :func:`rlns.find.optima.find_optima`, reached as ``rlns.find_optima`` (the
package root, lazily); :mod:`.args` its arguments, :mod:`.record` the spread sample and
saturation, :mod:`.search` the algorithm's re-runs, :mod:`.replicates` their confirmation,
:mod:`.polish` and :mod:`.probe` the local descents, :mod:`.workers` the parallel map.
"""

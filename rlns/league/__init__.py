"""The league (``rlns-league``, ``python -m rlns.league``): every entry on the 20 CEC 2013
functions, ranked (docs/cec2013.md).

:mod:`.command` the command (:mod:`.args` its arguments, parsed before the heavy imports:
``--help`` stays light), :mod:`.table` the table, :mod:`.data` the runs it reads (shipped
or recorded), :mod:`.stats` its statistics, :mod:`.settings` each entry's settings source,
:mod:`.fairness` budgets and code versions, :mod:`.figure` its figure.
"""

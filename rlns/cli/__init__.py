"""The command lines (``rlns-run``, ``rlns-analyze``, ``rlns-data``, ``rlns-ik``; ``rlns-league``
is :mod:`rlns.league.command`): :mod:`.run`, :mod:`.analyze`, :mod:`.data`, :mod:`.ik`, with
:mod:`.overrides` (overrides checked before Hydra) and :mod:`.help` (``rlns-run --help``).

Empty on purpose: a command imports only its own module, so ``--help`` stays light.
"""

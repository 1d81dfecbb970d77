"""``python -m rlns.league``: rlns-league (:func:`rlns.league.table.main`)."""

from rlns.league.table import main

main()

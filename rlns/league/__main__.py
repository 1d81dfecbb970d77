"""``python -m rlns.league``: rlns-league (:func:`rlns.league.table.main`), its exit status too."""

import sys

from rlns.league.table import main

if __name__ == "__main__":
    sys.exit(main())

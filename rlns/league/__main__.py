"""``python -m rlns.league``: rlns-league (:func:`rlns.league.command.main`), its exit status too."""

import sys

from rlns.league.command import main

if __name__ == "__main__":
    sys.exit(main())

"""``rlns.results``, as users write it (``rlns.results.ResultFileError``, README): a
re-export of :mod:`rlns.run.results`, where the result files are read and written."""

from rlns.run.results import ResultFileError as ResultFileError
from rlns.run.results import read_results as read_results

"""Reports of recorded runs (``rlns-analyze``, the paper's tables): :mod:`.analysis` the
statistics of cells, :mod:`.tables` the tables, :mod:`.platform` the machines a table's
runs were made on, :mod:`.figures` rlns-analyze's figures, :mod:`.paper_figures` the paper's
figure kinds, :mod:`.ioh` the runs exported in the IOHprofiler format (``--export ioh``).
"""

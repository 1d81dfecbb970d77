# Runs execute on this machine: in-process (runner.workers=1) or in a pool of worker
# processes (default 2). Every field and its default: Runner in rlns/config/validation.py.
backend: local

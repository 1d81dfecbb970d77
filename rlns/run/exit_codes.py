"""Exit statuses shared by the commands that run experiments (rlns-run, rlns-league, the runners)."""

EXIT_INTERRUPTED = 130  # 128 + SIGINT, as a shell reports a Ctrl-C (other signals: rlns.run.interrupts.exit_status)

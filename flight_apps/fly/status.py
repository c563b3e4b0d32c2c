"""Exit status of ``fly`` (module docstring of :mod:`flight_apps.fly`): 0 every criterion passed, 1
a criterion failed, 2 bad scenario or arguments, 3 a node died, did not stop cleanly, or the run
stalled / timed out, 130 interrupted (SIGINT/SIGTERM)."""

EXIT_OK, EXIT_CRITERIA, EXIT_USAGE, EXIT_NODE, EXIT_INTERRUPTED = 0, 1, 2, 3, 130

#: The verdict line ``fly: <scenario>: <verdict>`` for each status.
VERDICTS = {
    EXIT_OK: "PASS",
    EXIT_CRITERIA: "FAIL (acceptance criteria)",
    EXIT_NODE: "FAIL (node/run error)",
    EXIT_INTERRUPTED: "INTERRUPTED",
}

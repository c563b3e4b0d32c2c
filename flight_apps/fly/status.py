"""Exit status of ``fly`` (the table in docs/scenarios.md): 0 every criterion passed, 1 a criterion
failed, 2 bad scenario or arguments (nothing was started), 3 a node died, did not stop cleanly, or
the run stalled / timed out, 4 the flight passed but its recording did not (the bag misses frames
or was not closed: judged on the bag itself, apart from the flight), 130 interrupted
(SIGINT/SIGTERM)."""

EXIT_OK, EXIT_CRITERIA, EXIT_USAGE, EXIT_NODE, EXIT_RECORDING, EXIT_INTERRUPTED = (
    0,
    1,
    2,
    3,
    4,
    130,
)

#: The verdict line ``fly: <scenario>: <verdict>`` for each status.
VERDICTS = {
    EXIT_OK: "PASS",
    EXIT_CRITERIA: "FAIL (acceptance criteria)",
    EXIT_USAGE: "FAIL (bad input)",
    EXIT_NODE: "FAIL (node/run error)",
    EXIT_RECORDING: "PASS (criteria), FAIL (recording)",
    EXIT_INTERRUPTED: "INTERRUPTED",
}

"""Start-up failure and shutdown order of every node process, kept free of heavy imports (numpy, numba) so
that the analysis and replay nodes can use it without loading the physics."""


def construct_node(cls, *args, **kwargs):
    """``cls(*args, **kwargs)`` for a node class; if the constructor fails after rclpy's ``Node.__init__``
    has made the DDS participant, publishers and services (a parameter out of range, an unknown vehicle),
    that half-built node is destroyed here, while the context is still valid, and the exception goes on.
    Without this it was left to the garbage collector at interpreter exit, after ``rclpy.shutdown``."""
    node = cls.__new__(cls)
    try:
        node.__init__(*args, **kwargs)
    except BaseException:
        try:
            node.destroy_node()
        except Exception:   # Node.__init__ itself failed: nothing of it to destroy
            pass
        raise
    return node


def stop_signal_handling():
    """End rclpy's signal handling before any guard condition or node of this process is destroyed.

    rclpy (7.1, ``src/rclpy/signal_handler.cpp``) hands SIGINT/SIGTERM to a helper thread that walks the
    list of registered SIGINT guard conditions and triggers each one, without a lock.  The first trigger
    wakes this process's spin loop, which then tears down; if the teardown destroys a guard condition (ours
    in :func:`spin_fast`, the executor's) while the helper thread is still walking the list, the thread
    touches freed memory: the SIGSEGV seen at SIGINT (native stack: ``rcl_trigger_guard_condition`` in the
    signal thread while the main thread was in ``destroy_publisher``).  ``uninstall_signal_handlers`` joins
    that thread, so after this call nothing triggers a guard condition any more.

    Further SIGINT/SIGTERM during the teardown are ignored (SIGKILL still ends the process), so a second
    Ctrl-C cannot cut short a logger that is closing its bag.  Safe to call more than once.
    """
    import signal

    from rclpy.signals import uninstall_signal_handlers
    for _ in range(3):   # a KeyboardInterrupt can still arrive before the handlers are replaced
        try:
            uninstall_signal_handlers()
            # SIG_IGN, not a Python function: the interpreter's finalization resets Python-level handlers to
            # SIG_DFL, and a signal arriving then would still kill the exiting process (status -2)
            for sig in (signal.SIGINT, signal.SIGTERM):
                signal.signal(sig, signal.SIG_IGN)
            return
        except KeyboardInterrupt:
            continue

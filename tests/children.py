"""Child processes the tests signal."""
import signal


def default_sigint() -> None:
    """A child's preexec_fn: SIGINT at its default disposition. A shell starts background
    jobs with SIGINT ignored, a child inherits that, and Python then installs no
    KeyboardInterrupt for it: `pytest &` would otherwise see the child ignore the signal
    the test sends."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)

"""``design-gains`` answers a Ctrl-C during start-up (while NumPy, SciPy, CVXPY load) like one later."""

import signal
import subprocess
import sys
import time

import pytest


def _hear_sigint() -> None:
    # A shell without job control starts background jobs with SIGINT ignored, and a child inherits that;
    # Python then installs no handler and the signal would be dropped. Ctrl-C reaches a foreground command.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("delay", [0.15, 0.4])
def test_a_ctrl_c_while_importing_is_one_line_and_exit_130(delay: float) -> None:
    child = subprocess.Popen([sys.executable, "-c", "import sys; from lmi_design._launch import main; sys.exit(main())",
                              "list"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             preexec_fn=_hear_sigint)
    time.sleep(delay)
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    if child.returncode == 0:  # the machine was fast enough to finish first: nothing to see
        pytest.skip("the command finished before the interrupt")
    if child.returncode == -signal.SIGINT and not err:  # before Python installed its handler: no output at all
        pytest.skip("the interrupt came before the interpreter started")
    assert child.returncode == 130, err.decode()
    assert b"Traceback" not in err and err.decode().strip() == "design-gains: interrupted"


def test_importing_the_package_loads_no_numerical_library() -> None:
    code = "import sys, lmi_design._launch; print(any(m in sys.modules for m in ('numpy', 'cvxpy', 'scipy')))"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip() == "False"

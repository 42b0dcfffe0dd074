"""
``wire-interference``: offline analysis of a robot described by a ROS 2 parameter file.

Commands:

- ``section``: the workspace section and the interference lines at one height and
  orientation (the paper's Fig. 1), as JSON and as a figure;
- ``check``: one pose: is it safe, and how close is it to the limits and to interference?
  Exit code 0 when safe, 1 when a pair or wire interferes or a length is outside its limits.
- ``path``: a planned motion through poses: certified free of interference, or where not
  (``analysis.path_check``); exit code 0 when valid, 1 when not.
- ``workspace``: the certified constant-orientation workspace in 3-D and its
  interference-free cells (``analysis.workspace``), as text, JSON and a figure;
- ``total-workspace``: the positions free for every orientation of a set, certified
  (``analysis.total_workspace``), as text and JSON;
- ``sweep``: many cases of one analysis over orientations, sets and design changes, as tasks
  on Dask (``sweeps``): a table, a journal to resume from, a figure. Exit code 1 when a case
  failed (recorded with its error), 130 when interrupted (run it again to resume).

The parser (``cli.parser``), the runners (``cli.commands``) and the text summaries
(``cli.summaries``) are modules of their own. Invalid input prints
``wire-interference: error: <parameter>: <problem>`` and exits 2.
"""

import signal
import sys

from wire_interference.cli.parser import parser
from wire_interference.errors import InputError


def console():
    """
    Run ``wire-interference`` as a program: ``main``, ending as a shell tool ends.

    A reader that goes away (``... | head``) ends it as it ends ``cat``: by SIGPIPE, quietly
    (the shell sees 141), instead of a BrokenPipeError traceback.
    """
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.exit(main())


def main(argv=None):
    """Run the CLI; return the exit code (0; 1 for an unsafe pose or path; 2 for bad input)."""
    command_line = parser()
    arguments = command_line.parse_args(argv)
    try:
        return arguments.command(arguments)
    except InputError as error:
        command_line.exit(2, f'{command_line.prog}: error: {error}\n')


if __name__ == '__main__':
    console()

"""The ``smds`` program: ``python -m smds_cli`` and the installed ``smds`` script both start here.

The command line is imported inside :func:`main`, so that Ctrl-C while the scientific libraries
load ends with one line and exit code 130 instead of a traceback; SIGTERM unwinds the same way
(exit code 143), so no temporary output is left behind.
"""

from __future__ import annotations

import signal
import sys

INTERRUPTED_EXIT = 130
TERMINATED_EXIT = 143


def _terminate(signum, frame) -> None:
    raise SystemExit(TERMINATED_EXIT)


def _interrupt(signum, frame) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the first Ctrl-C counts; more change nothing
    raise KeyboardInterrupt


def main() -> None:
    """Run the command line with the arguments of this process."""
    if sys.argv[1:] == ["--version"]:  # what `smds --version` prints, without building the command line
        from smds_cli import __version__

        sys.stdout.write(f"smds {__version__}\n")
        return
    signal.signal(signal.SIGTERM, _terminate)
    signal.signal(signal.SIGINT, _interrupt)
    try:
        from smds_cli.cli import app

        app(prog_name="smds")  # a command's own Ctrl-C is one line there (cli.app.handle_errors)
    except KeyboardInterrupt:  # while the libraries load, or typer builds the command line
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        sys.stderr.write("smds: interrupted while starting\n")
        sys.exit(INTERRUPTED_EXIT)


if __name__ == "__main__":
    main()

"""The `biped-drake` entry point (the options are in `arguments.py`, the commands in `commands.py`).

It sets up what must hold before pydrake, matplotlib and the rest are imported (which
takes about a second): SIGTERM ends a run as Ctrl-C does, and either one, even during that
import, ends in one line and exit status 130, never a traceback. (Only the interpreter's
own start, before this module runs, is out of its reach.)
"""

import contextlib
import os
import signal
import sys

INTERRUPTED = "biped-drake: interrupted; no output folder was changed"


def closed_stdout(what):
    """The one line, and exit status 2, when the reader of stdout went away (`| head`)
    before `what` was printed; stdout then points at /dev/null, so the flush at exit is quiet."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    print(f"biped-drake: error: standard output was closed before {what} was printed", file=sys.stderr)
    return 2


def interrupt(signum, frame):
    """A SIGTERM handler that ends a run as Ctrl-C does (scripts use it too)."""
    raise KeyboardInterrupt


def _import_commands():
    """`commands`, imported with SIGINT and SIGTERM only noted meanwhile: an interrupt
    raised inside a compiled module's initialisation (pydrake's) surfaces as an ImportError
    with a traceback. Returns (the module, whether a signal came)."""
    noted = []
    previous = {s: signal.signal(s, lambda signum, frame: noted.append(signum))
                for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        from biped_drake import commands
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    return commands, bool(noted)


def main(argv=None):
    # A path that is not valid in the terminal's encoding is printed escaped, not lost.
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure"):  # a terminal's or a pipe's; not a capture's StringIO
            stream.reconfigure(errors="backslashreplace")
    previous = signal.signal(signal.SIGTERM, interrupt)  # staging folders removed, workers stopped
    try:
        commands, interrupted = _import_commands()
        if interrupted:
            raise KeyboardInterrupt
        return commands.run(sys.argv[1:] if argv is None else argv)
    except KeyboardInterrupt:  # before the commands could catch it
        print(INTERRUPTED, file=sys.stderr)
        return 130
    finally:
        with contextlib.suppress(KeyboardInterrupt):  # a SIGTERM now finds the run already over
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())

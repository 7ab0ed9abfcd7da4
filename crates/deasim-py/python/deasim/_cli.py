"""The ``deasim`` command of the wheel: the Rust CLI itself, linked into the
extension module (``_core.cli``), not a second implementation. Its output, files and
exit codes are the cargo-built binary's."""

import sys
from typing import List, Optional

from . import _core


def main(argv: Optional[List[str]] = None) -> None:
    """Runs ``deasim`` with ``argv`` (default ``sys.argv``: the program name first) and
    exits with its exit code (0 done, 1 I/O failure, 2 bad input, 130 interrupted)."""
    args = list(sys.argv if argv is None else argv)
    # The program name the CLI's usage lines show is the command's, whatever path
    # the console script or ``python -m deasim`` was started by.
    args[0] = "deasim"
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(_core.cli(args))


if __name__ == "__main__":
    main()

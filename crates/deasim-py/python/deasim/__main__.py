"""``python -m deasim``: the ``deasim`` command (see :mod:`deasim._cli`)."""

from ._cli import main

main()

"""``python -m hearth``: the command line (see :mod:`hearth.cli`)."""

from hearth.cli import main

raise SystemExit(main())

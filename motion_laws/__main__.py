"""``python -m motion_laws``: the ``motion-laws`` command line."""

from .cli import main

raise SystemExit(main())

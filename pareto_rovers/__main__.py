"""``python -m pareto_rovers``: the same as the ``pareto-rovers`` command."""

from .cli import main

raise SystemExit(main())

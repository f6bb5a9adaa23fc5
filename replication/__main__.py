"""``python -m replication``: the command line (``replication/__init__.py`` has set
single-threaded numerics before anything imported numpy)."""

from replication.cli import main

raise SystemExit(main())

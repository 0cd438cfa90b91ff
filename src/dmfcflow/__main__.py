"""``python -m dmfcflow`` is the ``dmfcflow`` command."""

from dmfcflow.cli import main

raise SystemExit(main())

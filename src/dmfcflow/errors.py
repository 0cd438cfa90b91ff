"""The package's one error base class.

Every error the package raises for bad input (raw data, configuration, parameter
files, artifacts, infeasible requests) derives from :class:`DmfcflowError`, itself a
``ValueError``, so callers catch one class: ``workflow_support.run`` turns it into a
clean job failure (message on stderr, no traceback) and ``dmfcflow.cli`` into exit 1.
"""

from __future__ import annotations


class DmfcflowError(ValueError):
    """An error whose message is meant for the user (names file/row/column/key)."""

"""dmfcflow: operating strategies that hold an active DMFC's voltage in a band.

The science of the workflow lives here; ``workflow/scripts`` only read inputs, call
this package and write outputs.
"""

__version__ = "0.1.0"

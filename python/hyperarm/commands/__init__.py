"""Sub-commands of the ``hyperarm`` command line, one module each."""

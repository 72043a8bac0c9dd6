"""Sub-commands of the ``cfddem`` CLI, one module each."""

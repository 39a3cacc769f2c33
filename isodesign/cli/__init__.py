"""The command line: ``app`` (parsing, exit codes), one module per command (``analyse``,
``run``, ``validate``), ``notices`` (how load warnings print)."""

"""The command line.

Package map:

- ``app``: the console entry point; it imports nothing heavy before it knows the command.
- ``commands``: the Typer app, each command registered as the command line names it.
- ``analyse_command``, ``run_command``, ``validate_command``: one module per command.
- ``notices``: how the warnings of loading a file print; ``wording``: shared terminal words.
"""

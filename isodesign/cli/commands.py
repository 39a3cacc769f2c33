"""The ``isodesign`` commands, ``analyse``, ``run`` and ``validate``, wired into one Typer app.

Each sub-command lives in its own module; this one only wires them together and turns
:class:`~isodesign.errors.IsodesignError` into one line on stderr and exit code 2. The entry
point is :func:`isodesign.cli.app.main`.
"""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from isodesign.errors import IsodesignError

app = typer.Typer(
    name="isodesign",
    help="Isotropic-acceleration analysis and actuator sizing of robot arms.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    # help texts carry units in brackets ("[m]", "[v; w]"): plain text, not rich markup
    rich_markup_mode=None,
)

EXIT_BAD_INPUT = 2


def _print_version(requested: bool) -> None:
    if requested:
        from isodesign import __version__

        print(f"isodesign {__version__}")
        raise typer.Exit(0)


@app.callback()
def _options(
    version: Annotated[
        bool,
        typer.Option(
            "--version",
            help="Print the version and exit.",
            callback=_print_version,
            is_eager=True,
        ),
    ] = False,
) -> None:
    """Isotropic-acceleration analysis and actuator sizing of robot arms."""


def register(only: str | None = None) -> None:
    """Register the sub-commands not registered yet, importing their modules; ``only``: just
    that one (the command line names it, and the others' modules need not be imported)."""
    from importlib import import_module

    registered = {command.name for command in app.registered_commands}
    for name in COMMANDS if only is None else (only,):
        if name not in registered:
            module = import_module(f"isodesign.cli.{name}_command")
            app.command(name)(getattr(module, name))
    app.registered_commands.sort(key=lambda command: COMMANDS.index(command.name or ""))


COMMANDS = ("analyse", "run", "validate")
"""The sub-commands, each the function of its name in ``isodesign.cli.<name>_command``."""


def _usage_errors() -> tuple[type[Exception], ...]:
    """The exception classes of command-line usage errors (unknown option, bad value...).

    Typer >= 0.29 raises its vendored click's exceptions (subclasses of ``TyperException``);
    older versions raise those of the ``click`` package.
    """
    classes: list[type[Exception]] = []
    if hasattr(typer, "TyperException"):
        classes.append(typer.TyperException)
    try:
        import click
    except ImportError:  # pragma: no cover - typer >= 0.29 does not need click
        pass
    else:
        classes.append(click.ClickException)
    return tuple(classes)


def dispatch(args: list[str]) -> int:
    """Run the command line ``args``; returns the exit code."""
    register(only=args[0] if args[:1] and args[0] in COMMANDS else None)
    try:
        # NOTE: with standalone_mode=False click returns a typer.Exit code instead of raising it.
        code = app(args=args, standalone_mode=False)
    except IsodesignError as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except typer.Exit as done:
        return int(done.exit_code)
    except typer.Abort:
        print("error: aborted", file=sys.stderr)
        return EXIT_BAD_INPUT
    except _usage_errors() as error:
        if type(error).__name__ == "NoArgsIsHelpError":
            # a bare `isodesign`: the help (typer's rich help prints itself and returns "")
            text = error.format_message()  # type: ignore[attr-defined]
            if text.strip():
                print(text, file=sys.stderr)
            return EXIT_BAD_INPUT
        # format_message names the option: "Invalid value for '--payload': ..."
        message = error.format_message()  # type: ignore[attr-defined]
        print(f"error: {' '.join(message.split())}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return code if isinstance(code, int) else 0

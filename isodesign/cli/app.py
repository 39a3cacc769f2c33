"""The ``isodesign`` command line: ``analyse``, ``run`` and ``validate``.

Each sub-command lives in its own module; this one only wires them together and turns
:class:`~isodesign.errors.IsodesignError` into one line on stderr and exit code 2.
"""

from __future__ import annotations

import sys

import typer

from isodesign.errors import IsodesignError

app = typer.Typer(
    name="isodesign",
    help="Isotropic-acceleration analysis and actuator sizing of robot arms.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

EXIT_BAD_INPUT = 2


def _register() -> None:
    from isodesign.cli import analyse_command, run_command, validate_command

    app.command("analyse")(analyse_command.analyse)
    app.command("run")(run_command.run)
    app.command("validate")(validate_command.validate)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    _register()
    try:
        # NOTE: with standalone_mode=False click returns a typer.Exit code instead of raising it.
        code = app(args=argv, standalone_mode=False)
    except IsodesignError as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except typer.Exit as done:
        return int(done.exit_code)
    except (typer.BadParameter, typer.Abort) as error:  # pragma: no cover - click formats these
        print(f"error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as error:  # click usage errors
        import click

        if isinstance(error, click.exceptions.ClickException):
            print(f"error: {error.format_message()}", file=sys.stderr)
            return EXIT_BAD_INPUT
        raise
    return code if isinstance(code, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

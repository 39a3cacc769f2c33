"""The collector pause of a command's start-up: off inside, what was made frozen, state restored."""

from __future__ import annotations

import gc

from isodesign.collector import collector_paused


def test_collection_is_off_inside_and_what_was_made_is_frozen() -> None:
    gc.enable()
    before = gc.get_freeze_count()
    try:
        with collector_paused():
            assert not gc.isenabled()
            made = [[index] for index in range(1000)]
        assert gc.isenabled()
        assert gc.get_freeze_count() >= before + len(made)
    finally:
        gc.unfreeze()


def test_without_freeze_nothing_is_frozen() -> None:
    before = gc.get_freeze_count()
    with collector_paused(freeze=False):
        assert not gc.isenabled()
        made = [[index] for index in range(1000)]
    assert gc.isenabled() and gc.get_freeze_count() == before and made


def test_a_command_line_given_to_main_freezes_nothing(capsys) -> None:
    """Tests and programs that call ``main`` with their own arguments keep their garbage
    collectable; the console script (no arguments given) freezes its imports."""
    from isodesign.cli.app import main

    before = gc.get_freeze_count()
    assert main(["run", "no-such-study.yaml"]) == 2
    assert gc.get_freeze_count() == before
    capsys.readouterr()


def test_a_collector_that_was_off_stays_off() -> None:
    gc.disable()
    try:
        with collector_paused():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()
        gc.unfreeze()

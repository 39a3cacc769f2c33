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


def test_a_collector_that_was_off_stays_off() -> None:
    gc.disable()
    try:
        with collector_paused():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()
        gc.unfreeze()

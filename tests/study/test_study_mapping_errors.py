"""A scalar or a wrong key where a study file wants a mapping (``payload: 2000``) is answered
in the file's terms: the keys to write, the line probably meant, and the user's own key path,
never the name of the class that reads it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from study_support import GRID_STUDY, write_study

from isodesign.errors import ConfigError
from isodesign.study.study_file_reader import load_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")
CLASS_NAME = re.compile(r"[A-Z][a-z]+[A-Z]\w*|instance of")
SIZING = {"requirements": {"a_iso": 1.0}}


def _message(tmp_path: Path, **changes: object) -> str:
    with pytest.raises(ConfigError) as info:
        load_study(write_study(tmp_path, GRID_STUDY, **changes))
    assert not CLASS_NAME.search(str(info.value)), str(info.value)
    return str(info.value)


def test_a_payload_given_as_a_number_says_what_to_write(tmp_path):
    message = _message(tmp_path, payload=2000)
    assert message.endswith(
        "study.yaml: payload: expected a mapping with the keys mass (required), inertia; "
        "got 2000 (was `payload: {mass: 2000}` meant?)"
    )
    load_study(write_study(tmp_path, GRID_STUDY, payload={"mass": 2000}))  # as suggested


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ({"variants": {"a": {"payload": 5}}}, "variants.a.payload: expected a mapping with the keys mass (required), inertia; got 5 (was `payload: {mass: 5}` meant?)"),
        ({"requirements": {"a_iso": 3}}, "requirements.a_iso: expected a mapping with the keys min, max; got 3"),
        ({"output": "none"}, "output: expected a mapping with the keys "),
        ({"sizing": 2000}, "sizing: expected a mapping with the keys "),
        ({"sizing": {**SIZING, "nlp": 1}}, "sizing.nlp: expected a mapping with the keys "),
        ({"sizing": {**SIZING, "catalogue": {"zz": 1}}}, "sizing.catalogue.zz: unknown key"),
    ],
)  # fmt: skip
def test_no_message_names_a_class(tmp_path, changes, expected):
    assert expected in _message(tmp_path, **changes)

import json
import math

import pytest
from pydantic import ValidationError

from service.demonstration import Demonstration
from service.errors import OutsideWorld
from service.worlds import load_world

BASE = {"schema": "demonstration/v1", "id": "d1", "objects": [{"id": "o1", "type": "bowl"}]}


def make(**parts):
    return Demonstration.model_validate({**BASE, **parts})


def fault(**parts) -> str:
    with pytest.raises(ValidationError) as info:
        make(**parts)
    return str(info.value)


def test_sample_validates_whole(sample):
    assert len(sample) == 62
    d = next(d for d in sample if d.id == "1204142055")
    assert d.levels == ["qualitative", "symbolic"]
    assert len(d.segments) == 12 and len(d.relations) == 520


def test_cleaning_alias_is_normalised_not_dropped():
    """The format keeps the names as given; the world reads its aliases as what they stand
    for."""
    d = make(
        segments=[{"start": 1, "end": 5, "action": "cleaning", "affordances": {"o1": "cleanable"}}]
    )
    assert d.segments[0].action == "cleaning"
    admitted = load_world("cad120").admit(d)
    assert admitted.segments[0].action == "scrubbing"
    assert admitted.segments[0].affordances == {"o1": "scrubbable"}


def test_a_world_names_what_it_lacks_by_field_with_the_nearest_name():
    d = make(
        segments=[
            {"start": 0, "end": 1, "action": "reaching"},
            {"start": 2, "end": 3, "action": "juggling", "affordances": {"o1": "movabel"}},
        ]
    )
    with pytest.raises(OutsideWorld) as raised:
        load_world("cad120").admit(d)
    faults = {f["loc"]: f["msg"] for f in raised.value.faults}
    assert set(faults) == {("segments", 1, "action"), ("segments", 1, "affordances", "o1")}
    assert "unknown action 'juggling' in world 'cad120'" in faults[("segments", 1, "action")]
    assert "did you mean 'movable'?" in faults[("segments", 1, "affordances", "o1")]


@pytest.mark.parametrize(
    "parts, expected",
    [
        ({}, "empty"),
        (
            {
                "objects": [{"id": "o1", "type": "bowl"}, {"id": "o1", "type": "cup"}],
                "segments": [{"start": 0, "end": 1, "action": "null"}],
            },
            "objects[1].id: duplicate",
        ),
        ({"relations": [{"frame": 1, "pairs": {"head|o9": "near"}}]}, "unknown entity 'o9'"),
        ({"relations": [{"frame": 1, "pairs": {"head|o1": "close"}}]}, "outside the QDC"),
        (
            {"relations": [{"frame": 2, "pairs": {}}, {"frame": 2, "pairs": {}}]},
            "relations[1].frame: frames must increase",
        ),
        (
            {
                "segments": [
                    {"start": 0, "end": 10, "action": "null"},
                    {"start": 5, "end": 20, "action": "null"},
                ]
            },
            "segments[1]: overlaps",
        ),
        (
            {
                "relations": [{"frame": 1, "pairs": {}}, {"frame": 9, "pairs": {}}],
                "segments": [{"start": 1, "end": 30, "action": "null"}],
            },
            "outside the recorded",
        ),
        ({"segments": [{"start": 0, "end": 1, "action": "jug gling"}]}, "action"),
        ({"frames": [{"frame": 1, "joints": {"head": [0.0, math.nan, 1.0]}}]}, "finite"),
        ({"frames": [{"frame": 1, "joints": {"head": [0.0, math.inf, 1.0]}}]}, "finite"),
        ({"frames": [{"frame": 1, "objects": {"o2": [0.0, 0.0, 1.0]}}]}, "unknown object id"),
        ({"segments": [{"start": 0, "end": 1, "action": "null", "extra": 1}]}, "extra"),
    ],
)
def test_faults_name_the_field_and_reason(parts, expected):
    assert expected in fault(**parts)


def test_without_labels_drops_only_labels(sample):
    d = next(d for d in sample if d.relations and d.segments)
    bare = d.without_labels()
    assert bare.intent is None and bare.segments is None
    assert bare.relations == d.relations and bare.objects == d.objects


def test_a_bad_pair_key_in_every_frame_is_reported_once_at_its_first_frame():
    relations = [
        {"frame": i, "pairs": {"left_hand|o1": "far", "spoon|o1": "near"}} for i in range(500)
    ]
    message = fault(relations=relations)
    assert message.count("unknown entity 'spoon'") == 1
    assert "relations[0].pairs['spoon|o1']" in message


# -- the CAD-120 boundary glitch ------------------------------------------------------------


def _segments(*spans):
    return [{"start": a, "end": b, "action": "null"} for a, b in spans]


def test_a_segment_starting_on_the_previous_end_is_moved_a_frame_and_noted():
    d = make(segments=_segments((0, 10), (10, 20), (20, 30), (31, 40)))
    assert [(s.start, s.end) for s in d.segments] == [(0, 10), (11, 20), (21, 30), (31, 40)]
    assert [r.field for r in d.repairs] == ["segments[1].start", "segments[2].start"]
    assert [r.value for r in d.repairs] == [11, 21]
    assert str(d.repairs[1]) == (
        "segments[2].start: 20 moved to 21: the segment started on the frame segments[1] ends "
        "on (a CAD-120 labelling glitch); that frame stays with segments[1]"
    )
    # The repaired values are a valid demonstration of their own, with nothing to repair.
    again = Demonstration.model_validate(d.model_dump(by_alias=True))
    assert again.segments == d.segments and again.repairs == ()
    assert make(segments=_segments((0, 10), (11, 20))).repairs == ()


def test_the_boundary_is_resolved_from_json_and_from_keywords_alike():
    data = {**BASE, "segments": _segments((0, 10), (10, 20))}
    for d in (Demonstration.model_validate_json(json.dumps(data)), Demonstration(**data)):
        assert d.segments[1].start == 11 and [r.field for r in d.repairs] == ["segments[1].start"]


@pytest.mark.parametrize(
    "spans, expected",
    [
        # A real overlap of more than the boundary frame stays an error, naming the segment.
        (
            ((0, 10), (9, 20)),
            "segments[1]: overlaps or precedes segments[0] (starts at 9, previous ends at 10)",
        ),
        (((0, 10), (15, 20), (12, 30)), "segments[2]: overlaps or precedes segments[1]"),
        # A one-frame segment on the boundary would be left empty: not repaired either.
        (((0, 10), (10, 10)), "segments[1]: its only frame, 10, is the frame segments[0] ends on"),
    ],
)
def test_overlaps_beyond_the_boundary_frame_are_still_refused(spans, expected):
    assert expected in fault(segments=_segments(*spans))

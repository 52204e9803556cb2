"""schemathesis hooks (loaded by tests/integration/test_schemathesis.py through
``SCHEMATHESIS_HOOKS``): the generated requests keep the rules the OpenAPI document states
but JSON Schema cannot (each schema's ``x-affirl-rules``), so that ``positive_data_acceptance``
checks everything else.

One hook per rule, each named after it and saying in its docstring which documented rule it
applies. Each changes only the positive cases (a negative one is meant to be refused), and
only so that the case stays valid by the document: it drops what names an unknown id,
renumbers frames, reorders segments, pads lists to the length a rule asks. They are
``map_case`` hooks, the kind schemathesis applies in every phase it generates cases in
(coverage, fuzzing, stateful); the examples phase sends the document's own examples, which
keep the rules. Nothing here filters a failure or widens a check's expected statuses.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from typing import Any

import schemathesis
from schemathesis import Case, HookContext, Response

from service.demonstration import LEVEL_PARTS, MAX_FRAME
from service.vocabulary import JOINTS
from service.worlds import World, load_world

# -- what the hooks share -------------------------------------------------------------------


def _positive(case: Case) -> bool:
    """A case generated to be valid: the ones positive_data_acceptance judges."""
    meta = case.meta
    return meta is not None and meta.generation.mode.is_positive


def _dicts(node: Any) -> Iterator[dict[str, Any]]:
    """Every JSON object in ``node``, outermost first."""
    if isinstance(node, dict):
        yield node
        for value in list(node.values()):
            yield from _dicts(value)
    elif isinstance(node, list):
        for value in node:
            yield from _dicts(value)


def _object_ids(objects: Any) -> list[str] | None:
    """The ids of a request's objects, in either form (a list of {id, type} or a map)."""
    if isinstance(objects, list):
        return [o["id"] for o in objects if isinstance(o, dict) and isinstance(o.get("id"), str)]
    if isinstance(objects, dict):
        return list(objects)
    return None


def _holders(body: Any) -> Iterator[tuple[dict[str, Any], list[str]]]:
    """Every object of the body that has objects and the frames about them (a demonstration,
    an action or state advice request), with its object ids; a metric frame's own
    ``objects`` (it has a ``frame``) is not one."""
    for node in _dicts(body):
        if "objects" in node and "frame" not in node:
            ids = _object_ids(node["objects"])
            if ids is not None:
                yield node, ids


def _relation_frames(holder: dict[str, Any]) -> list[dict[str, Any]]:
    frames = [f for f in holder.get("relations") or [] if isinstance(f, dict)]
    before = holder.get("previous_relations")
    return frames + ([before] if isinstance(before, dict) else [])


def _metric_frames(holder: dict[str, Any]) -> list[dict[str, Any]]:
    frames = [f for f in holder.get("frames") or [] if isinstance(f, dict)]
    before = holder.get("previous_frame")
    return frames + ([before] if isinstance(before, dict) else [])


def _keep_known(frames: list[dict[str, Any]], metric: list[dict[str, Any]], ids: list[str]):
    entities = set(ids) | set(JOINTS)
    for frame in frames:
        pairs = frame.get("pairs")
        if isinstance(pairs, dict):
            for key in list(pairs):
                parts = key.split("|")
                if len(parts) != 2 or parts[0] == parts[1] or not set(parts) <= entities:
                    del pairs[key]
    for frame in metric:
        positions = frame.get("objects")
        if isinstance(positions, dict):
            for key in list(positions):
                if key not in ids:
                    del positions[key]


def _number(value: Any) -> bool:
    """A JSON number (an integer may come as 12.0)."""
    return isinstance(value, int | float) and not isinstance(value, bool)


def _increasing(frames: list[Any]) -> None:
    """Frame numbers made to increase, each at least the one it had, or (when that would
    pass the document's maximum) consecutive from the first, or as near it as fits."""
    numbered = [f for f in frames if isinstance(f, dict) and _number(f.get("frame"))]
    last = -1
    for frame in numbered:
        frame["frame"] = max(int(frame["frame"]), last + 1)
        last = frame["frame"]
    if last > MAX_FRAME:
        first = min(numbered[0]["frame"], MAX_FRAME + 1 - len(numbered))
        for i, frame in enumerate(numbered):
            frame["frame"] = first + i


def _operation(context: HookContext) -> tuple[str, str]:
    operation = context.operation
    assert operation is not None
    return operation.method.upper(), operation.path


MapCase = Callable[[HookContext, Case], Case]


def rule(*operations: str) -> Callable[[MapCase], MapCase]:
    """Registers a rule's function as a ``map_case`` hook of the positive cases, of the
    ``operations`` ("POST /advice/intent") only when some are named (schemathesis'
    ``apply_to`` filter)."""

    def register(function: MapCase) -> MapCase:
        def on_positive(context: HookContext, case: Case) -> Case:
            return function(context, case) if _positive(case) else case

        hook = schemathesis.hook("map_case")
        for operation in operations:
            method, path = operation.split(" ")
            hook = hook.apply_to(method=method, path=path)
        hook(on_positive)
        return function

    return register


# -- demonstration/v1 (x-affirl-rules of Demonstration, ActionAdviceRequest, StateRequest) ---


@rule()
def unique_ids(context: HookContext, case: Case) -> Case:
    """Demonstration "unique ids": no two objects have the same id. Keeps the first object
    of each id (uniqueItems already keeps an object from being listed twice)."""
    for holder, _ in _holders(case.body):
        objects = holder["objects"]
        if isinstance(objects, list):
            seen: set[str] = set()
            kept = []
            for o in objects:
                if not isinstance(o, dict) or o.get("id") not in seen:
                    kept.append(o)
                    seen.add(o.get("id") if isinstance(o, dict) else None)
            holder["objects"] = kept
    return case


@rule()
def known_ids(context: HookContext, case: Case) -> Case:
    """Demonstration "known ids" (also ActionAdviceRequest's and StateRequest's "as a
    demonstration's"): a pair key names two different entities, each an object id of
    ``objects`` or a joint; a metric frame's and a segment's objects are ids of ``objects``.
    Drops the keys that name another."""
    for holder, ids in _holders(case.body):
        _keep_known(_relation_frames(holder), _metric_frames(holder), ids)
        _keep_known_affordances(holder.get("segments") or [], ids)
    return case


def _keep_known_affordances(segments: list[Any], ids: list[str]) -> None:
    for segment in segments:
        affordances = segment.get("affordances") if isinstance(segment, dict) else None
        if isinstance(affordances, dict):
            for key in list(affordances):
                if key not in ids:
                    del affordances[key]


def _world_of(context: HookContext, case: Case) -> World:
    """The world whose names a case's request must give: the Breakfast world's for a
    request that names it (its model, its world, its stream's model), else the first
    world's (the default model's and the Advisor's)."""
    stream = _stream(context, case) or {}
    body = case.body if isinstance(case.body, dict) else {}
    named = {body.get("world"), body.get("model"), stream.get("model")}
    return load_world("breakfast" if "breakfast" in named else "cad120")


@rule()
def the_models_world(context: HookContext, case: Case) -> Case:
    """Every request's "the model's world": each object type, action and affordance it
    names is one of its world's. Puts the world's first name where the case has another."""
    world = _world_of(context, case)
    types, actions, affordances = world.object_types, world.action_names, world.affordance_names
    for node in _dicts(case.body):
        kind = node.get("type")
        if isinstance(node.get("id"), str) and isinstance(kind, str) and kind not in types:
            node["type"] = types[0]  # a demonstration's object
        objects = node.get("objects")
        if isinstance(objects, dict) and "frame" not in node:  # the map form of objects
            for key, value in objects.items():
                if isinstance(value, str) and value not in types:
                    objects[key] = types[0]
        if "start" in node and isinstance(node.get("action"), str):  # a segment
            if node["action"] not in actions:
                node["action"] = actions[0]
            for key, value in (node.get("affordances") or {}).items():
                if isinstance(value, str) and value not in affordances:
                    node["affordances"][key] = affordances[0]
        if isinstance(node.get("previous_action"), str) and node["previous_action"] not in actions:
            node["previous_action"] = actions[0]
    return case


@rule()
def increasing_frames(context: HookContext, case: Case) -> Case:
    """Demonstration "increasing frames": the frame numbers of relations, and of frames,
    increase. Raises each number to one past the one before it where it is not."""
    for holder, _ in _holders(case.body):
        for part in ("relations", "frames"):
            if isinstance(holder.get(part), list):
                _increasing(holder[part])
    return case


@rule()
def ordered_segments(context: HookContext, case: Case) -> Case:
    """Demonstration "ordered segments": in time order, not overlapping, within the frames
    relations and frames record. Starts each segment after the one before, ends it no
    earlier than it starts, keeps it in the recorded span (a segment with no room left in it
    is dropped, which leaves the relations or frames that recorded the span)."""
    for holder, _ in _holders(case.body):
        segments = holder.get("segments")
        if not isinstance(segments, list) or not segments:
            continue
        numbers = [
            f["frame"]
            for part in ("relations", "frames")
            for f in holder.get(part) or []
            if isinstance(f, dict) and _number(f.get("frame"))
        ]
        low, high = (min(numbers), max(numbers)) if numbers else (0, None)
        holder["segments"] = _in_order(segments, low, high)
    return case


def _in_order(segments: list[Any], low: int, high: int | None) -> list[Any]:
    """``segments`` from frame ``low`` on, each after the one before and ending no earlier
    than it starts, up to frame ``high`` (the document's maximum when None): the ones with
    no room left are dropped."""
    high = MAX_FRAME if high is None else high
    kept, last = [], low - 1
    for segment in segments:
        start = max(int(segment["start"]), last + 1)
        if start > high:
            break
        end = min(max(int(segment["end"]), start), high)
        kept.append({**segment, "start": start, "end": end})
        last = end
    return kept


# -- /advice/action -------------------------------------------------------------------------


@rule("POST /advice/action")
def frame_before(context: HookContext, case: Case) -> Case:
    """ActionAdviceRequest "the frame before": previous_relations' (previous_frame's) frame
    is before the segment's first. Numbers the frame before one before the segment's, or
    leaves it out for a segment that starts at frame 0."""
    if not isinstance(case.body, dict):
        return case
    for part, context_field in (("relations", "previous_relations"), ("frames", "previous_frame")):
        frames, before = case.body.get(part), case.body.get(context_field)
        if isinstance(before, dict) and isinstance(frames, list) and frames:
            first = int(frames[0]["frame"])
            if before["frame"] >= first:
                if first:
                    before["frame"] = first - 1
                else:
                    case.body[context_field] = None
    return case


@rule("POST /advice/action")
def summary_objects(context: HookContext, case: Case) -> Case:
    """ActionAdviceRequest "a summary's objects": summary.objects summarises exactly the
    objects; and SegmentSummaryIn "ordered": end is not before start. Gives each object one
    of the generated summaries, and swaps a start after the end."""
    if not isinstance(case.body, dict):
        return case
    summary = case.body.get("summary")
    ids = _object_ids(case.body.get("objects"))
    if isinstance(summary, dict) and ids and summary.get("objects"):
        given = itertools.cycle(list(summary["objects"].values()))
        summary["objects"] = {o: next(given) for o in ids}
        if summary["end"] < summary["start"]:
            summary["start"], summary["end"] = summary["end"], summary["start"]
    return case


# -- /advice/reward, /advice/intent ------------------------------------------------------------


@rule("POST /advice/reward")
def one_intent(context: HookContext, case: Case) -> Case:
    """RewardAdviceRequest "one intent": the demonstrations are labelled with one intent at
    most. Labels them all with the first one's."""
    if not isinstance(case.body, dict):
        return case
    demonstrations = case.body.get("demonstrations")
    if isinstance(demonstrations, list) and demonstrations:
        intent = demonstrations[0].get("intent")
        for demo in demonstrations:
            if intent is None:
                demo.pop("intent", None)
            else:
                demo["intent"] = intent
    return case


@rule("POST /advice/reward")
def one_shape(context: HookContext, case: Case) -> Case:
    """Episode "one shape": every step has as many rows of features as the first, each one
    value per feature name, and its action indexes a row. Repeats or cuts rows and values
    to those lengths (values added are 0), and takes the action modulo the rows."""
    if not isinstance(case.body, dict):
        return case
    episode = case.body.get("episode")
    if not isinstance(episode, dict):
        return case
    n_features = len(episode["feature_names"])
    n_actions = len(episode["steps"][0]["features"])
    for step in episode["steps"]:
        rows = list(itertools.islice(itertools.cycle(step["features"]), n_actions))
        step["features"] = [(list(row) + [0.0] * n_features)[:n_features] for row in rows]
        step["action"] %= n_actions
    return case


@rule("POST /advice/intent")
def one_weight_per_criterion(context: HookContext, case: Case) -> Case:
    """IntentAdviceRequest "one weight per criterion": every weights list is as long as
    criteria. Cuts a longer one, pads a shorter one with 0."""
    if not isinstance(case.body, dict):
        return case
    n = len(case.body["criteria"])
    case.body["weights"] = {
        intent: (list(w) + [0.0] * n)[:n] for intent, w in case.body["weights"].items()
    }
    return case


# -- /models ---------------------------------------------------------------------------------


@rule("POST /models")
def something_to_train(context: HookContext, case: Case) -> Case:
    """TrainRequest "something to train": a demonstration with an intent label carries a
    level asked for. Names the levels the labelled demonstrations carry when none of those
    asked for is."""
    if not isinstance(case.body, dict):
        return case
    carried = [
        level
        for level, part in LEVEL_PARTS.items()
        for demo in case.body["demonstrations"]
        if demo.get("intent") and demo.get(part)
    ]
    asked = case.body.get("levels") or list(LEVEL_PARTS)
    if carried and not set(carried) & set(asked):
        case.body["levels"] = sorted(set(carried))
    return case


@rule("POST /models")
def learnable(context: HookContext, case: Case) -> Case:
    """TrainRequest "learnable": learn_mln needs demonstrations with labelled segments and
    per-frame relations, unless only the symbolic level is trained. Trains with the
    service's MLNs (learn_mln false) when there are none."""
    if not isinstance(case.body, dict) or not case.body.get("learn_mln"):
        return case
    demos = case.body["demonstrations"]
    if not any(d.get("segments") and d.get("relations") for d in demos):
        case.body["learn_mln"] = False
    return case


# -- /recognize ------------------------------------------------------------------------------


@rule("POST /recognize")
def carried_level(context: HookContext, case: Case) -> Case:
    """RecognizeRequest "carried level": the level asked for is one the demonstration
    carries (the body's is stated in JSON Schema; the query's, used when the body names
    none, cannot be related to the body). Leaves out a query level the demonstration does
    not carry."""
    if not isinstance(case.body, dict):
        return case
    level = (case.query or {}).get("level")
    wrapped = "demonstration" in case.body
    demo = case.body.get("demonstration") if wrapped else case.body
    lacking = level in LEVEL_PARTS and isinstance(demo, dict) and not demo.get(LEVEL_PARTS[level])
    if lacking and not (wrapped and case.body.get("level")):
        del case.query["level"]
    return case


# -- /streams (x-affirl-rules of StreamChunk: the stream's state decides) ----------------------

# what the run's streams are, from the answers of POST /streams and of their chunks
STREAMS: dict[str, dict[str, Any]] = {}


@schemathesis.hook
def after_call(context: HookContext, case: Case, response: Response) -> None:
    """Records each stream the run opened or sent a chunk to, as the service answered it:
    the state the chunk rules below read."""
    method, path = _operation(context)
    chunk_or_opening = path in ("/streams", "/streams/{stream_id}/frames")
    if method == "POST" and chunk_or_opening and response.status_code in (200, 201):
        stream = response.json()
        STREAMS[stream["id"]] = stream


def _stream(context: HookContext, case: Case) -> dict[str, Any] | None:
    if not isinstance(case.body, dict):
        return None
    return STREAMS.get((case.path_parameters or {}).get("stream_id", ""))


def _of_kind(part: str, frame: int) -> dict[str, Any]:
    """The least a chunk's ``part`` holds about ``frame``: a relation frame without pairs, a
    metric frame without positions, a segment of that one frame."""
    if part == "segments":
        return {"start": frame, "end": frame, "action": "null"}
    return {"frame": frame, **({"pairs": {}} if part == "relations" else {})}


@rule("POST /streams/{stream_id}/frames")
def the_streams_kind(context: HookContext, case: Case) -> Case:
    """StreamChunk "the stream's kind": a chunk carries what its stream's level takes and
    neither of the others. Gives the chunk's frames (segments) the stream's kind, keeping
    their numbers (a segment's, its start)."""
    stream = _stream(context, case)
    if stream is None:
        return case
    part = LEVEL_PARTS[stream["level"]]
    moved = [
        item
        for other in LEVEL_PARTS.values()
        if other != part
        for item in case.body.pop(other, None) or []
    ]
    numbers = [item.get("frame", item.get("start")) for item in moved if isinstance(item, dict)]
    if numbers and not case.body.get(part):
        case.body[part] = [_of_kind(part, n) for n in numbers if _number(n)]
    return case


@rule("POST /streams/{stream_id}/frames")
def the_streams_objects(context: HookContext, case: Case) -> Case:
    """StreamChunk "the stream's objects" (and "increasing frames", "ordered segments"
    within the chunk): its pair keys, frames and segments' affordances name the stream's
    objects; its frame numbers increase, its segments are in order. Drops the keys that name
    others, renumbers."""
    if isinstance(case.body, dict) and isinstance(case.body.get("segments"), list):
        # in order within the chunk even for a stream these hooks did not see opened
        case.body["segments"] = _in_order(case.body["segments"], 0, None)
    stream = _stream(context, case)
    if stream is None:
        return case
    ids = [o["id"] for o in stream["objects"]]
    _keep_known(
        [f for f in case.body.get("relations") or [] if isinstance(f, dict)],
        [f for f in case.body.get("frames") or [] if isinstance(f, dict)],
        ids,
    )
    for part in ("relations", "frames"):
        if isinstance(case.body.get(part), list):
            _increasing(case.body[part])
    if isinstance(case.body.get("segments"), list):
        _keep_known_affordances(case.body["segments"], ids)
    return case


@rule("POST /streams/{stream_id}/frames")
def frames_before_the_end(context: HookContext, case: Case) -> Case:
    """StreamChunk "frames before the end": a chunk without frames (segments) comes after a
    chunk with some. Gives such a chunk to a stream without any one frame (numbered 0)."""
    stream = _stream(context, case)
    if stream is None or stream["frames_seen"]:
        return case
    part = LEVEL_PARTS[stream["level"]]
    if not case.body.get(part):
        case.body[part] = [_of_kind(part, 0)]
    return case

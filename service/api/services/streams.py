"""Streams: recognition that follows a demonstration as its frames (or segments) arrive."""

from __future__ import annotations

import time
from typing import Any

from pydantic import ValidationError

from service.api import mappers
from service.api import schemas as s
from service.api.problems import Conflict, InvalidInput, Problem, invalid_from
from service.api.services.context import ServiceContext
from service.api.services.models import ModelService
from service.demonstration import LEVEL_PARTS, Demonstration, DemoObject, Repair
from service.store import StreamEntry
from service.streaming import Item, StreamFollower, first_frame

# A chunk's frames (segments) as the follower takes them: a demonstration of the stream's
# objects with them (None for a chunk that only ends the stream), and the boundary glitches
# resolved in its segments.
Taken = tuple[Demonstration | None, list[Repair]]


class StreamService:
    def __init__(self, context: ServiceContext, models: ModelService) -> None:
        self.context = context
        self.models = models

    def open(self, req: s.StreamOpenRequest, client: str = "") -> s.StreamOut:
        """Open a stream for ``client`` (who it is from, for the per-client bound)."""
        ctx = self.context
        model = self.models.get(req.model, "model")
        objects = [
            {"id": o, "type": t}
            for o, t in ctx.checks.request_objects(req.objects, model.world).items()
        ]
        header = _header(objects, req.units, "stream")
        _, model_level = model.level_for(header, req.level)
        meta = {
            "name": req.id,
            "objects": objects,
            "units": req.units,
            "level": req.level,
            "model": model.id,
            "method": req.method or model.recognizers[model_level].method,
        }
        stream_id = ctx.streams.open(meta, client)
        with ctx.streams.stream(stream_id) as entry:
            return self._out(entry, self._follower(entry), time.perf_counter())

    def append(self, stream_id: str, chunk: s.StreamChunk) -> s.StreamOut:
        began = time.perf_counter()
        with self.context.streams.stream(stream_id) as entry:
            follower = self._follower(entry)
            frames, repairs = self._checked(follower, chunk)
            if frames is not None:  # its names the model's world's, aliases read (422)
                world = self.models.get(entry.meta["model"], "model").world
                frames = self.context.checks.in_world(frames, world, ("body",))
            # on disk first: a chunk the journal could not keep is refused, not half taken;
            # as sent (its glitches resolved again when it is read back)
            with entry.appending(chunk.model_dump_json(exclude_none=True).encode()):
                follower.extend(frames, chunk.end, repairs)
            return self._out(entry, follower, began)

    def get(self, stream_id: str) -> s.StreamOut:
        with self.context.streams.stream(stream_id) as entry:
            return self._out(entry, self._follower(entry), time.perf_counter())

    def close(self, stream_id: str) -> None:
        self.context.streams.close(stream_id)

    # -- internals --------------------------------------------------------------------------
    @staticmethod
    def _demonstration(parts: dict[str, Any]) -> Demonstration:
        """``parts`` as a demonstration (its checks: object ids, pair entities, frames)."""
        try:
            return Demonstration.model_validate(parts)
        except ValidationError as exc:
            raise invalid_from(exc) from None

    def _follower(self, entry: StreamEntry) -> StreamFollower:
        """This worker's follower of the stream, brought up to date with the chunks other
        workers recorded."""
        meta = entry.meta
        if entry.state is None:
            header = _header(meta["objects"], meta["units"], meta["name"] or entry.id)
            model = self.models.get(meta["model"], "model")
            entry.state = StreamFollower(header, meta["level"], model.scae)
        follower: StreamFollower = entry.state
        for line in entry.unseen():
            follower.extend(*self._recorded(entry, follower, line))
        return follower

    def _recorded(
        self, entry: StreamEntry, follower: StreamFollower, line: bytes
    ) -> tuple[Demonstration | None, bool, list[Repair]]:
        """A journal line's chunk as the follower takes it; 409 for one that is not a chunk
        of this stream after the ones before (its checksum verified, it was written so)."""
        try:
            chunk = s.StreamChunk.model_validate_json(line)
            items, repairs = self._items(follower, chunk)
            frames = self._frames(follower, items)
            if frames is not None:
                frames = self.models.get(entry.meta["model"], "model").world.admit(frames)
        except (ValueError, Problem) as exc:
            raise entry.corrupt(f"holds a chunk this stream cannot take ({exc})") from None
        if follower.ended or not self._follows(follower, items):
            raise entry.corrupt(
                "holds a chunk that does not follow the one before it (frames must increase, "
                "segments follow each other, and nothing follows an end)"
            )
        return frames, chunk.end, repairs

    @staticmethod
    def _items(follower: StreamFollower, chunk: s.StreamChunk) -> tuple[list[Item], list[Repair]]:
        """The chunk's frames of the stream's kind; segments with their boundary glitches
        resolved after the stream's (StreamFollower.resolved), and the repairs."""
        if follower.level == "symbolic":
            segments, repairs = follower.resolved(chunk.segments or [])
            return list(segments), repairs
        return list(getattr(chunk, follower.part) or []), []

    @staticmethod
    def _follows(follower: StreamFollower, items: list[Item]) -> bool:
        """Whether a chunk's ``items`` begin after the stream's last frame."""
        last = follower.last_frame
        return not items or last is None or first_frame(items) > last

    def _frames(self, follower: StreamFollower, items: list[Item]) -> Demonstration | None:
        """A chunk's frames (segments) as a demonstration (None for an end without any)."""
        if not items:
            return None
        header = follower.header
        return self._demonstration(
            {
                "id": header.id,
                "objects": [o.model_dump() for o in header.objects],
                "units": header.units,
                follower.part: items,
            }
        )

    def _checked(self, follower: StreamFollower, chunk: s.StreamChunk) -> Taken:
        """The chunk as the follower takes it, or the problem that refuses the chunk (the
        stream then stays as it was)."""
        part, unit = follower.part, follower.unit
        if follower.ended:
            raise Conflict(
                f"the stream has ended (a chunk said end: true) and takes no more {unit}; "
                "open a new one with POST /streams",
                last_frame=follower.last_frame,
            )
        for other in (p for p in LEVEL_PARTS.values() if p != part):
            if getattr(chunk, other) is not None:
                raise InvalidInput(
                    f"body.{other}: a {follower.level} stream takes {part}, not {other} "
                    f"(the level is chosen when the stream is opened)",
                    errors=[_error(other, f"a {follower.level} stream takes {part}")],
                )
        sent = getattr(chunk, part)
        if not sent and chunk.end and follower.frames_seen:
            return None, []
        if not sent:
            raise InvalidInput(
                f"body.{part}: the chunk has no {unit}; send the next {unit} as "
                f'{{"{part}": [...]}} (a chunk that only ends the stream, '
                f'{{"end": true}}, comes after its {unit})',
                errors=[_error(part, f"the chunk has no {unit}")],
            )
        for limit, variable in self._limits(follower):
            self.context.checks.count(
                follower.frames_seen + len(sent),
                limit,
                f"body.{part}",
                f"{unit} with the {follower.frames_seen} the stream has",
                variable,
            )
        items, repairs = self._items(follower, chunk)
        if not self._follows(follower, items):
            # a chunk of a stream's past, not a malformed one: the client may have sent it
            # twice, whose first was taken (so 409, as for frames, not 422)
            first, last = first_frame(items), follower.last_frame
            if part == "segments":
                where = f"body.{part}[0].start"
                why = (
                    f"the segment starts at {first}, not after the end ({last}) of the "
                    "stream's last segment; segments follow each other across chunks"
                )
            else:
                where = f"body.{part}[0].frame"
                why = (
                    f"frame {first} does not follow the stream's last frame {last}; frames "
                    "must increase across chunks"
                )
            raise Conflict(
                f"{where}: {why} (a chunk sent twice, or out of order?)",
                last_frame=last,
                field=where,
            )
        return self._frames(follower, items), repairs

    def _limits(self, follower: StreamFollower) -> list[tuple[int, str]]:
        """What bounds the stream's frames: AFFIRL_MAX_STREAM_FRAMES, a segment counting as a
        frame, and at the symbolic level also AFFIRL_MAX_SEGMENTS, which bounds the whole
        demonstration /recognize would take."""
        settings = self.context.settings
        limits = [(settings.max_stream_frames, "AFFIRL_MAX_STREAM_FRAMES")]
        if follower.level == "symbolic":
            limits.append((settings.max_segments, "AFFIRL_MAX_SEGMENTS"))
        return limits

    def _out(self, entry: StreamEntry, follower: StreamFollower, began: float) -> s.StreamOut:
        meta = entry.meta
        settings = self.context.settings
        recognition = None
        if follower.trajectory is not None:
            model = self.models.get(meta["model"], "model")
            _, model_level = model.level_for(follower.header, follower.level)
            abstracted = time.perf_counter()
            ranked = follower.rank(
                model, model_level, meta["method"], self.context.settings.decide_at
            )
            done = time.perf_counter()
            assert ranked is not None
            timing = s.Timing(
                total_ms=mappers.ms(done - began),
                abstraction_ms=mappers.ms(abstracted - began),
                ranking_ms=mappers.ms(done - abstracted),
            )
            recognition = mappers.recognize_response(
                follower.header,
                model,
                follower.level,
                model_level,
                ranked,
                timing,
                open_end=follower.open_end,
            )
            if follower.repairs:  # the header has none: its segments came after it
                warnings = [str(r) for r in follower.repairs]
                recognition = recognition.model_copy(update={"warnings": warnings})
        return s.StreamOut(
            id=entry.id,
            model=meta["model"],
            method=meta["method"],
            level=meta["level"],
            objects=list(follower.header.objects),
            units=follower.header.units,
            frames_seen=follower.frames_seen,
            ended=follower.ended,
            last_frame=follower.last_frame,
            max_frames=min(limit for limit, _ in self._limits(follower)),
            idle_timeout=settings.stream_idle,
            recognition=recognition,
        )


def _header(objects: list[dict[str, str]], units: str, name: str) -> Demonstration:
    """The stream's demonstration before its frames: its objects are a request's, checked
    (RequestObjects), and it has no frames yet, which a demonstration/v1 document may not."""
    return Demonstration.model_construct(
        id=name, objects=[DemoObject(**o) for o in objects], units=units
    )


def _error(part: str, reason: str) -> dict[str, Any]:
    return {"field": f"body.{part}", "pointer": f"/{part}", "reason": reason, "type": "value_error"}

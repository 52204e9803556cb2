"""Streams: recognition that follows a demonstration as its frames arrive."""

from __future__ import annotations

import time
from typing import Any

from pydantic import ValidationError

from service.api import mappers
from service.api import schemas as s
from service.api.problems import Conflict, InvalidInput, Problem, invalid_from
from service.api.services.context import ServiceContext
from service.api.services.models import ModelService
from service.demonstration import Demonstration, DemoObject
from service.store import StreamEntry
from service.streaming import StreamFollower


class StreamService:
    def __init__(self, context: ServiceContext, models: ModelService) -> None:
        self.context = context
        self.models = models

    def open(self, req: s.StreamOpenRequest, client: str = "") -> s.StreamOut:
        """Open a stream for ``client`` (who it is from, for the per-client bound)."""
        ctx = self.context
        objects = [{"id": o, "type": t} for o, t in ctx.checks.request_objects(req.objects).items()]
        header = _header(objects, req.units, "stream")
        model = self.models.get(req.model, "model")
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
            frames = self._checked(follower, chunk)
            # on disk first: a chunk the journal could not keep is refused, not half taken
            with entry.appending(chunk.model_dump_json(exclude_none=True).encode()):
                follower.extend(frames, chunk.end)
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
    ) -> tuple[Demonstration | None, bool]:
        """A journal line's chunk as the follower takes it; 409 for one that is not a chunk
        of this stream after the ones before (its checksum verified, it was written so)."""
        try:
            chunk = s.StreamChunk.model_validate_json(line)
            frames = self._frames(follower, chunk)
        except (ValueError, Problem) as exc:
            raise entry.corrupt(f"holds a chunk this stream cannot take ({exc})") from None
        relations = getattr(chunk, follower.part) or []
        if follower.ended or (
            relations
            and follower.last_frame is not None
            and relations[0].frame <= follower.last_frame
        ):
            raise entry.corrupt(
                "holds a chunk that does not follow the one before it (frames must increase, "
                "and nothing follows an end)"
            )
        return frames, chunk.end

    def _frames(self, follower: StreamFollower, chunk: s.StreamChunk) -> Demonstration | None:
        """The chunk's frames as a demonstration (None for an end without frames)."""
        if not getattr(chunk, follower.part):
            return None
        header = follower.header
        return self._demonstration(
            {
                "id": header.id,
                "objects": [o.model_dump() for o in header.objects],
                "units": header.units,
                follower.part: getattr(chunk, follower.part),
            }
        )

    def _checked(self, follower: StreamFollower, chunk: s.StreamChunk) -> Demonstration | None:
        """The chunk's frames as a demonstration (None for an end without frames), or the
        problem that refuses the chunk (the stream then stays as it was)."""
        part = follower.part
        if follower.ended:
            raise Conflict(
                "the stream has ended (a chunk said end: true) and takes no more frames; "
                "open a new one with POST /streams",
                last_frame=follower.last_frame,
            )
        other = "frames" if part == "relations" else "relations"
        frames = getattr(chunk, part)
        if getattr(chunk, other) is not None:
            raise InvalidInput(
                f"body.{other}: a {follower.level} stream takes {part}, not {other} "
                f"(the level is chosen when the stream is opened)",
                errors=[_error(other, f"a {follower.level} stream takes {part}")],
            )
        if not frames and chunk.end and follower.frames_seen:
            return None
        if not frames:
            raise InvalidInput(
                f"body.{part}: the chunk has no frames; send the next frames as "
                f'{{"{part}": [...]}} (a chunk that only ends the stream, '
                '{"end": true}, comes after its frames)',
                errors=[_error(part, "the chunk has no frames")],
            )
        limit = self.context.settings.max_stream_frames
        self.context.checks.count(
            follower.frames_seen + len(frames),
            limit,
            f"body.{part}",
            f"frames with the {follower.frames_seen} the stream has",
            "AFFIRL_MAX_STREAM_FRAMES",
        )
        first = frames[0].frame
        if follower.last_frame is not None and first <= follower.last_frame:
            raise Conflict(
                f"body.{part}[0].frame: frame {first} does not follow the stream's last frame "
                f"{follower.last_frame}; frames must increase across chunks (a chunk sent "
                "twice, or out of order?)",
                last_frame=follower.last_frame,
                field=f"body.{part}[0].frame",
            )
        return self._frames(follower, chunk)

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
                open_end=not follower.ended,
            )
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
            max_frames=settings.max_stream_frames,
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

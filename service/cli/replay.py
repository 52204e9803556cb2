"""``affirl replay``: play a demonstration/v1 file to a service as a stream, at the speed it
was recorded, and print the ranking each time it changes (what a robot's bridge would do)."""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import httpx

from service.domain import METHODS

__all__ = ["add_replay", "certainty"]


def add_replay(sub: Any) -> None:
    rp = sub.add_parser(
        "replay",
        help="play a demonstration file to a service as a stream",
        description="Open a stream on a running service (POST /streams), send the file's "
        "per-frame relations (or metric frames, or labelled segments) in chunks at --fps, and "
        "print the top "
        "intent, its score, whether it is decided and the frames seen each time the ranking "
        "changes; the stream is closed at the end. One HTTP connection carries it all: the "
        "worker it reaches follows the stream without re-reading it.",
    )
    rp.add_argument("file", type=Path, help="a demonstration/v1 JSON file")
    rp.add_argument(
        "--server",
        metavar="URL",
        help="base URL of an affirl service (AFFIRL_SERVER; default http://127.0.0.1:8000)",
    )
    rp.add_argument("--fps", type=float, default=30.0, help="frames per second (30; 0: at once)")
    rp.add_argument(
        "--chunk",
        type=int,
        help="frames per chunk (default 30), or labelled segments per chunk at the symbolic "
        "level (default 1, each sent when its last frame would have been recorded)",
    )
    rp.add_argument("--model", default="default", help="intent model id (default)")
    rp.add_argument("--method", choices=METHODS, help="default: the model's")
    rp.add_argument(
        "--level",
        choices=("qualitative", "metric", "symbolic"),
        help="what the chunks carry (default: relations when the file has them, else frames, "
        "else labelled segments, as an action segmenter sends them)",
    )
    rp.add_argument("--api-key", help="X-API-Key for a keyed server (AFFIRL_READ_KEY)")
    rp.add_argument("--timeout", type=float, default=30.0, help="HTTP timeout in seconds")
    rp.add_argument("--json", action="store_true", help="print every answer as a JSON line")
    rp.set_defaults(func=cmd_replay)


# what a stream of each level takes, most concrete first (the default is the first a file has)
STREAMED = {"qualitative": "relations", "metric": "frames", "symbolic": "segments"}


class ReplayError(Exception):
    """What stops a replay, said for the user."""


def cmd_replay(args: argparse.Namespace) -> int:
    if (args.chunk is not None and args.chunk < 1) or args.fps < 0:
        print("error: --chunk must be at least 1 and --fps at least 0", file=sys.stderr)
        return 2
    try:
        document = json.loads(args.file.read_text(encoding="utf-8"))
        carried = [lv for lv, p in STREAMED.items() if document.get(p)]
        level = args.level or (carried[0] if carried else "qualitative")
        part = STREAMED[level]
        frames = document.get(part) or []
        if not frames:
            raise ReplayError(
                f"{args.file} has no {part} to stream at the {level} level (--level {level})"
                if args.level
                else f"{args.file} has neither relations, frames nor segments: nothing to stream"
            )
        if args.chunk is None:
            args.chunk = 1 if part == "segments" else 30
        server = (args.server or os.environ.get("AFFIRL_SERVER") or "http://127.0.0.1:8000").rstrip(
            "/"
        )
        key = args.api_key or os.environ.get("AFFIRL_READ_KEY")
        with httpx.Client(
            base_url=server, headers={"X-API-Key": key} if key else {}, timeout=args.timeout
        ) as http:
            return _replay(http, args, document, level, part, frames)
    except (OSError, ValueError) as exc:
        print(f"error: cannot read {args.file}: {exc}", file=sys.stderr)
        return 2
    except ReplayError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except httpx.HTTPError as exc:
        print(f"error: cannot reach the service: {exc}", file=sys.stderr)
        return 1


def _replay(
    http: httpx.Client,
    args: argparse.Namespace,
    document: dict[str, Any],
    level: str,
    part: str,
    frames: list[dict[str, Any]],
) -> int:
    opening = {"objects": document.get("objects"), "level": level, "model": args.model}
    opening |= {"units": document.get("units", "m"), "id": document.get("id")}
    if args.method:
        opening["method"] = args.method
    stream = _answer(http.post("/streams", json=opening), "opening the stream")
    url = f"/streams/{stream['id']}"
    began = time.monotonic()
    shown: tuple[Any, ...] | None = None
    try:
        first = _frame(frames[0], part, "start")
        for i in range(0, len(frames), args.chunk):
            if args.fps:  # each chunk leaves when its last frame would have been recorded
                last = _frame(frames[min(i + args.chunk, len(frames)) - 1], part, "end")
                time.sleep(max(0.0, began + (last - first + 1) / args.fps - time.monotonic()))
            answer = _answer(
                http.post(
                    f"{url}/frames",
                    json={part: frames[i : i + args.chunk], "end": i + args.chunk >= len(frames)},
                ),
                f"sending frames {i}-{min(i + args.chunk, len(frames)) - 1}",
            )
            recognition = answer["recognition"]
            now = (recognition["intent"], recognition["decided"]) if recognition else None
            if args.json:
                print(json.dumps(answer), flush=True)
            elif now != shown:
                print(_line(answer, len(frames), time.monotonic() - began), flush=True)
            shown = now
    finally:
        http.delete(url)
    if not args.json and answer["recognition"]:
        print(_line(answer, len(frames), time.monotonic() - began, final=True))
    return 0


def _frame(item: dict[str, Any], part: str, edge: str) -> int:
    """The frame number of a chunk's item: a frame's own, a segment's first or last."""
    return int(item[edge] if part == "segments" else item["frame"])


def _line(answer: dict[str, Any], total: int, seconds: float, final: bool = False) -> str:
    recognition = answer["recognition"]
    seen = f"{answer['frames_seen']:>5}/{total} frames {seconds:6.1f} s"
    if recognition is None:
        return f"{seen}  no state yet"
    top = recognition["ranking"][0]
    head = "final " if final else ""
    return f"{seen}  {head}{top['intent']:<20} {top['score']:.3f}  {certainty(recognition)}"


def certainty(recognition: dict) -> str:
    """How sure an answer is, in words: its confidence and whether it is decided, and why
    not."""
    confidence = recognition.get("confidence")
    sure = "no calibrated confidence" if confidence is None else f"confidence {confidence:.2f}"
    if recognition["decided"]:
        return f"{sure}, decided"
    return f"{sure}, undecided: {recognition['undecided']}"


def _answer(response: httpx.Response, doing: str) -> dict[str, Any]:
    try:
        body = response.json()
    except ValueError:
        body = {"detail": response.text[:300]}
    if response.is_success:
        return body
    faults = "".join(f"\n  {e['field']}: {e['reason']}" for e in body.get("errors") or [])
    raise ReplayError(f"{doing}: {response.status_code} {body.get('detail', body)}{faults}")

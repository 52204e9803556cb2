"""Reading ``demonstration/v1`` JSON files: one file into a validated :class:`Demonstration`,
every fault (not UTF-8, not JSON, a schema violation, a repair made on validation) located at
the line of the field it concerns."""

from __future__ import annotations

import json
import json.decoder
import re
from collections.abc import Iterable, Iterator
from pathlib import Path

from pydantic import ValidationError

from service.data.reports import Issues, LoadIssue
from service.demonstration import Demonstration
from service.errors import OutsideWorld
from service.faults import faults, format_loc, suggest
from service.worlds import World

__all__ = ["line_at", "read_demonstration_file", "repair_issues"]

_MAX_SCHEMA_ISSUES = 10  # per file: a file with 10 000 bad frames should not flood the report


def read_demonstration_file(
    path: Path, issues: Issues, world: World
) -> tuple[Demonstration, str] | None:
    """The demonstration in the JSON file ``path`` read in ``world`` and the file's text, or
    None when the file is not UTF-8, not JSON, not valid ``demonstration/v1`` or names what the
    world lacks (each fault reported to ``issues`` at its line); what validation repaired is
    reported as a warning."""
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        issues.add(path, raw.count(b"\n", 0, exc.start) + 1, f"not UTF-8 text: {exc.reason}")
        return None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        issues.add(path, exc.lineno, f"invalid JSON: {exc.msg} (column {exc.colno})")
        return None
    try:
        demo = Demonstration.model_validate(data)
    except ValidationError as exc:
        faults = list(_schema_faults(exc, text))
        for line, message in faults[:_MAX_SCHEMA_ISSUES]:
            issues.add(path, line, f"schema violation: {message}")
        if len(faults) > _MAX_SCHEMA_ISSUES:
            issues.add(
                path, None, f"schema violation: ... and {len(faults) - _MAX_SCHEMA_ISSUES} more"
            )
        return None
    try:
        demo = world.admit(demo)
    except OutsideWorld as exc:
        for fault in exc.faults[:_MAX_SCHEMA_ISSUES]:
            issues.add(
                path, line_at(text, fault["loc"]), f"{format_loc(fault['loc'])}: {fault['msg']}"
            )
        return None
    for issue in repair_issues(path, text, demo):
        issues.warn(issue.path, issue.line, issue.message)
    return demo, text


def repair_issues(path: Path, text: str, demo: Demonstration) -> list[LoadIssue]:
    """What validating the JSON ``text`` of ``path`` repaired in ``demo``
    (``Demonstration.repairs``), each at the line of the field it changed."""
    return [
        LoadIssue(Path(path), line_at(text, repair.loc), str(repair)) for repair in demo.repairs
    ]


def _schema_faults(exc: ValidationError, text: str) -> Iterator[tuple[int, str]]:
    """(line, message) per fault, located at the offending field in the JSON text."""
    for fault in faults(suggest(exc.errors(include_url=False), Demonstration)):
        yield line_at(text, fault.loc), str(fault)


_WS = re.compile(r"[ \t\n\r]*")
# the decoder's own string scanner: typeshed does not declare it, json.decoder has it
scanstring = json.decoder.scanstring  # type: ignore[attr-defined]


def _skip(text: str, pos: int) -> int:
    """The offset of the first non-blank character from ``pos`` on."""
    blank = _WS.match(text, pos)
    assert blank is not None, "[ \t\n\r]* matches everywhere"
    return blank.end()


_DECODER = json.JSONDecoder()


def _value_offset(text: str, loc: Iterable[str | int]) -> int:
    """Character offset of the JSON value at ``loc`` (keys and list indices) in ``text``.

    Stops at the deepest value that exists, so a missing field points at its parent object.
    ``text`` is known to be valid JSON, but any surprise falls back to the last offset reached.
    """
    pos = _skip(text, 0)
    for key in loc:
        try:
            child = _child_offset(text, pos, key)
        except (ValueError, IndexError):
            child = None
        if child is None:
            break
        pos = child
    return pos


def _child_offset(text: str, pos: int, key: str | int) -> int | None:
    opener = text[pos]
    if opener not in "{[":
        return None
    closer = "}" if opener == "{" else "]"
    i = _skip(text, pos + 1)
    index = 0
    while text[i] != closer:
        if opener == "{":
            name, i = scanstring(text, i + 1)
            i = _skip(text, i) + 1  # past ':'
            i = _skip(text, i)
            hit = name == str(key)
        else:
            hit = isinstance(key, int) and index == key
        if hit:
            return i
        _, i = _DECODER.raw_decode(text, i)
        i = _skip(text, i)
        if text[i] == ",":
            i = _skip(text, i + 1)
        index += 1
    return None


def line_at(text: str, loc: Iterable[str | int]) -> int:
    """The 1-based line of the JSON value at ``loc`` (keys and list indices) in ``text``, or of
    the deepest part of it that exists (see :func:`_value_offset`)."""
    return text.count("\n", 0, _value_offset(text, loc)) + 1

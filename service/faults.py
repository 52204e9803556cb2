"""Validation faults as a user reads them, the same from the service and from the loaders:
each at the path of the field it is about, written one way (``relations[100].pairs``,
``objects[0].id``), model-level faults split at the paths they start with, and a field name
that is a near miss of one the format has answered with the name ("did you mean
'relations'?")."""

from __future__ import annotations

import difflib
import functools
import json
import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from pydantic import TypeAdapter

from service.demonstration import FAULT_SEPARATOR

__all__ = ["Fault", "Loc", "faults", "format_loc", "moved", "parse_path", "suggest"]

Loc = tuple[str | int, ...]


@dataclass(frozen=True)
class Fault:
    """One fault: where (``loc``, keys and list indices), why, pydantic's error type and the
    input it was about."""

    loc: Loc
    reason: str
    kind: str
    input: Any = None

    @property
    def field(self) -> str:
        return format_loc(self.loc)

    def __str__(self) -> str:
        return f"{self.field}: {self.reason}" if self.loc else self.reason


_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# "objects[1].id: duplicate id" -- the model validators of demonstration/v1 prefix each fault
# with the path of the field it is about; those paths are moved into the fault's loc.
_PATH_PREFIX = re.compile(
    r"^([A-Za-z_]\w*(?:\[(?:\d+|'[^']*'|\"[^\"]*\")\]|\.[A-Za-z_]\w*)*): (.+)$", re.S
)
_PATH_PART = re.compile(r"\[(\d+)\]|\['([^']*)'\]|\[\"([^\"]*)\"\]|\.?([A-Za-z_]\w*)")


def format_loc(loc: Sequence[str | int]) -> str:
    """``("body", "frames", 0, "joints", "head", 0)`` -> ``body.frames[0].joints.head[0]``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif _IDENT.match(part):
            out += f".{part}" if out else part
        else:
            out += f"[{json.dumps(part)}]"
    return out


def parse_path(text: str) -> Loc:
    """The loc a path written by :func:`format_loc` (or with single quotes) names."""
    parts: list[str | int] = []
    for m in _PATH_PART.finditer(text):
        index, single, double, name = m.groups()
        if index is not None:
            parts.append(int(index))
        else:
            parts.append(single if single is not None else double if double is not None else name)
    return tuple(parts)


def moved(loc: Loc, move: tuple[Loc, Loc] | None) -> Loc:
    """``loc`` with the prefix ``move[0]`` replaced by ``move[1]`` (unchanged elsewhere)."""
    if move is None or loc[: len(move[0])] != move[0]:
        return loc
    return (*move[1], *loc[len(move[0]) :])


def faults(
    errors: Iterable[Mapping[str, Any]], prefix: Sequence[str | int] = ()
) -> Iterator[Fault]:
    """pydantic's error dicts as faults: a model-level ``value_error`` that joins several
    faults, each starting with its path (as demonstration/v1's checks do), is one fault per
    path; pydantic's "Value error, " is dropped."""
    for err in errors:
        loc: Loc = (*prefix, *err.get("loc", ()))
        message = str(err.get("msg", ""))
        kind = str(err.get("type", "value_error"))
        value = err.get("input")
        if kind == "json_invalid":
            ctx = err.get("ctx") or {}
            yield Fault(loc[:1], f"invalid JSON: {ctx.get('error', message)}", kind)
            continue
        if kind != "value_error":
            yield Fault(loc, message, kind, value)
            continue
        for piece in message.removeprefix("Value error, ").split(FAULT_SEPARATOR):
            m = _PATH_PREFIX.match(piece)
            if m:
                yield Fault((*loc, *parse_path(m.group(1))), m.group(2), kind, value)
            else:
                yield Fault(loc, piece, kind, value)


def suggest(
    errors: Iterable[Mapping[str, Any]], model: Any, root: Loc = ()
) -> list[Mapping[str, Any]]:
    """``errors`` of validating data as ``model`` (a type pydantic validates; the errors'
    locs start with ``root``), each field it does not have that is a near miss of one it has
    there (``relation``, ``Relations``, ``segment``) told the name it may have meant."""
    out: list[Mapping[str, Any]] = []
    for err in errors:
        loc = tuple(err.get("loc", ()))
        if err.get("type") == "extra_forbidden" and loc[: len(root)] == root and loc[len(root) :]:
            *parent, name = loc[len(root) :]
            known = _field_names(_schema(model), tuple(parent))
            near = difflib.get_close_matches(str(name), known, n=1)
            if near:
                err = {**err, "msg": f"{err.get('msg')}; did you mean {near[0]!r}?"}
        out.append(err)
    return out


@functools.cache
def _schema(model: Any) -> dict[str, Any]:
    return TypeAdapter(model).json_schema()


def _field_names(schema: Mapping[str, Any], loc: Loc) -> list[str]:
    """The property names of the object schemas ``loc`` may lead to in ``schema``."""
    found = _objects_at(schema, schema, loc)
    return sorted({name for node in found for name in node.get("properties", {})})


def _objects_at(root: Mapping[str, Any], node: Mapping[str, Any], loc: Loc) -> Iterator[Mapping]:
    ref = node.get("$ref")
    if isinstance(ref, str) and ref.startswith("#/$defs/"):
        node = root.get("$defs", {}).get(ref.removeprefix("#/$defs/"), {})
    for alternative in (*node.get("anyOf", ()), *node.get("oneOf", ()), *node.get("allOf", ())):
        yield from _objects_at(root, alternative, loc)
    if not loc:
        yield node
        return
    head, rest = loc[0], loc[1:]
    if isinstance(head, int):
        child = node.get("items")
    else:
        child = node.get("properties", {}).get(head, node.get("additionalProperties"))
    if isinstance(child, Mapping):
        yield from _objects_at(root, child, rest)

"""Worlds: what the system knows of a set of tasks, as data.

A world is a folder (docs/worlds.md): ``world.toml`` names its base actions (and the affordance
each activates), its affordances, intents and object types, and the label conventions of its
datasets; its O-PrO module(s) describe the object types for HermiT beside the core
``ontology/opro.owl``; ``rules/`` holds its MLN formulas (or uses the core templates of
``mln_rules/``) and their learned weights. Nothing below the command line names a world's
action, affordance or type: they come from here.

The bundled worlds are the folders next to this file; :func:`load_world` takes a bundled
world's name or any folder with a ``world.toml``.
"""

from __future__ import annotations

import difflib
import functools
import hashlib
import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mln_rules import RULES_DIR
from service.demonstration import Demonstration
from service.errors import OutsideWorld

WORLDS_DIR = Path(__file__).resolve().parent
DEFAULT_WORLD = "cad120"
WORLD_FILE = "world.toml"
_NAME = re.compile(r"^[a-z][a-z0-9_\-]{0,31}$")
_SYMBOL = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,63}$")


class WorldError(ValueError):
    """A world folder that cannot be read: names the file, the key and what to do."""


def nearest(name: str, known: Iterable[str]) -> str | None:
    """The known name closest to ``name`` (case-insensitive), if any is close."""
    known = list(known)
    lowered = {k.lower(): k for k in known}
    if name.lower() in lowered:
        return lowered[name.lower()]
    found = difflib.get_close_matches(name.lower(), list(lowered), n=1, cutoff=0.6)
    return lowered[found[0]] if found else None


def unknown_name(kind: str, name: str, known: Iterable[str], world: str | None) -> str:
    """The reason an unknown name is refused: the world's names and the nearest one (None:
    the world is the file being read, which the reason's caller names)."""
    known = list(known)
    hint = nearest(name, known)
    did_you_mean = f"; did you mean {hint!r}?" if hint else ""
    of = f" in world {world!r}" if world is not None else ""
    return f"unknown {kind} {name!r}{of}{did_you_mean} (known: {', '.join(known)})"


@dataclass(frozen=True)
class LabelRule:
    """What one dataset label says: the action and each named object's affordance (object
    types as keys: the label names types, a demonstration's objects are ids of them)."""

    action: str
    objects: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class World:
    """One world's vocabularies and knowledge, read from its folder (:func:`load_world`).
    Two worlds are the same when they are read from the same folder (``eq=False`` and the
    methods below: its tables are dicts, and a world is a key of caches)."""

    name: str
    folder: Path
    title: str
    intents: tuple[str, ...]
    object_types: tuple[str, ...]
    # base action -> the affordance it activates on the object it acts on (None: none)
    actions: Mapping[str, str | None]
    action_aliases: Mapping[str, str]
    affordances: tuple[str, ...]
    reward_affordances: tuple[str, ...]
    universal_affordances: frozenset[str]
    idle_affordance: str
    placed_affordance: str | None
    complements: Mapping[str, str]
    affordance_aliases: Mapping[str, str]
    idle_action: str
    names_every_object: bool
    # whether an idle segment at either end of a demonstration says nothing of its intent
    # (the camera ran before or after the act) and is left out of its episode
    trim_idle_ends: bool
    ontology: tuple[Path, ...]
    rules_dir: Path
    templates_dir: Path
    # dataset labels -> what they say (``put_egg2plate``), and the labels of no action (SIL)
    labels: Mapping[str, LabelRule] = field(default_factory=dict)
    idle_labels: frozenset[str] = frozenset()
    # the bundled demonstrations the world's default model is trained from, and what they are
    sample: Path | None = None
    sample_description: str = ""
    # a dataset's names of the intents -> the world's (Breakfast's ``salat`` -> ``salad``)
    intent_labels: Mapping[str, str] = field(default_factory=dict)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, World) and (self.name, self.folder) == (other.name, other.folder)

    def __hash__(self) -> int:
        return hash((self.name, self.folder))

    def __repr__(self) -> str:
        return f"World({self.name!r})"

    # ---- names

    @property
    def action_names(self) -> tuple[str, ...]:
        """Every name read as an action: the actions and their aliases."""
        return (*self.actions, *self.action_aliases)

    @property
    def affordance_names(self) -> tuple[str, ...]:
        return (*self.affordances, *self.affordance_aliases)

    def normalise_action(self, name: str) -> str:
        return self.action_aliases.get(name, name)

    def normalise_affordance(self, name: str) -> str:
        return self.affordance_aliases.get(name, name)

    def action_fault(self, name: str) -> str | None:
        """Why ``name`` is not one of the world's actions (None: it is, maybe by an alias)."""
        if self.normalise_action(name) in self.actions:
            return None
        return unknown_name("action", name, self.actions, self.name)

    def affordance_fault(self, name: str) -> str | None:
        if self.normalise_affordance(name) in self.affordances:
            return None
        return unknown_name("affordance", name, self.affordances, self.name)

    def object_type_fault(self, name: str) -> str | None:
        if name in self.object_types:
            return None
        return unknown_name("object type", name, self.object_types, self.name)

    def admit(self, demo: Demonstration) -> Demonstration:
        """``demo`` read in this world: its aliases replaced by the names they stand for, or
        :class:`~service.errors.OutsideWorld` naming every action, affordance and object type
        the world does not have (each by its field, with the world's names and the nearest)."""
        faults: list[dict[str, Any]] = []

        def fault(loc: tuple[str | int, ...], reason: str | None, value: str) -> None:
            if reason:
                faults.append({"loc": loc, "msg": reason, "type": "world", "input": value})

        for i, obj in enumerate(demo.objects):
            fault(("objects", i, "type"), self.object_type_fault(obj.type), obj.type)
        changed = False
        segments = []
        for i, seg in enumerate(demo.segments or ()):
            fault(("segments", i, "action"), self.action_fault(seg.action), seg.action)
            for held, label in seg.affordances.items():
                fault(("segments", i, "affordances", held), self.affordance_fault(label), label)
            action = self.normalise_action(seg.action)
            affordances = {o: self.normalise_affordance(f) for o, f in seg.affordances.items()}
            if action != seg.action or affordances != seg.affordances:
                changed = True
                seg = seg.model_copy(update={"action": action, "affordances": affordances})
            segments.append(seg)
        if faults:
            raise OutsideWorld(self.name, faults)
        if not changed:
            return demo
        admitted = demo.model_copy(update={"segments": segments})
        admitted._repairs = demo._repairs
        return admitted

    def use_of(self, affordances: Iterable[str]) -> str:
        """What an object is for, as the reward features name it: the affordances O-PrO says
        its type offers beyond what every object of the world does (``Offers(movable,
        placeable)`` for a book, a plate and a remote alike)."""
        return f"Offers({','.join(sorted(set(affordances) - self.universal_affordances))})"

    @property
    def has_learned_rules(self) -> bool:
        """Whether the world's MLN weights are learned (its levels below the symbolic one can
        be read: the Action advice infers with them)."""
        return all(
            (self.rules_dir / f"{n}.learned.mln").is_file() for n in ("action", "affordance")
        )

    def canonical_affordance(self, action: str) -> str | None:
        return self.actions.get(action)

    # ---- what the world is, for GET /worlds and a model's record

    def vocabulary(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "title": self.title,
            "intents": list(self.intents),
            "object_types": list(self.object_types),
            "actions": list(self.actions),
            "action_aliases": dict(self.action_aliases),
            "idle_action": self.idle_action,
            "affordances": list(self.affordances),
            "affordance_aliases": dict(self.affordance_aliases),
            "reward_affordances": list(self.reward_affordances),
            "labels": sorted(self.labels),
        }

    @functools.cached_property
    def digest(self) -> str:
        """A short digest of the world's files (a model records it with the world's name)."""
        h = hashlib.sha256()
        files = [self.folder / WORLD_FILE, *self.ontology]
        for path in files:
            h.update(path.name.encode())
            h.update(path.read_bytes())
        return h.hexdigest()[:16]


def _table(data: Mapping[str, Any], key: str, where: Path) -> dict[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise WorldError(f"{where}: [{key}] must be a table, not {type(value).__name__}")
    return value


def _names(data: Mapping[str, Any], key: str, where: Path, *, required: bool = True) -> list[str]:
    value = data.get(key)
    if value is None and not required:
        return []
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise WorldError(f"{where}: {key} must be a list of names (strings)")
    bad = [v for v in value if not _SYMBOL.match(v)]
    if bad:
        raise WorldError(
            f"{where}: {key} has names that are not identifiers (a letter, then letters, "
            f"digits or _): {', '.join(map(repr, bad))}"
        )
    if len(set(value)) != len(value):
        raise WorldError(f"{where}: {key} names one name twice")
    return value


def _name(table: Mapping[str, Any], key: str, where: str) -> str:
    value = table.get(key)
    if not isinstance(value, str):
        raise WorldError(f"{where}: {key} must be a name (a string)")
    return value


def _known(values: Iterable[str], known: Iterable[str], what: str, where: str) -> None:
    known = list(known)
    for value in values:
        if value not in known:
            raise WorldError(f"{where}: {unknown_name(what, value, known, None)}")


def read_world(folder: Path) -> World:
    """The world of ``folder`` (its ``world.toml``), every name checked against the others."""
    folder = folder.resolve()
    path = folder / WORLD_FILE
    if not path.is_file():
        raise WorldError(
            f"{folder} is not a world: it has no {WORLD_FILE} (see docs/worlds.md; bundled "
            f"worlds: {', '.join(bundled_worlds())})"
        )
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise WorldError(f"{path}: not valid TOML: {exc}") from exc
    name = data.get("name")
    if not isinstance(name, str) or not _NAME.match(name):
        raise WorldError(f"{path}: name must be lowercase letters, digits, _ or - (e.g. 'kitchen')")

    affordance_table = _table(data, "affordances", path)
    affordances = _names(affordance_table, "names", path)
    reward = _names(affordance_table, "reward", path)
    universal = _names(affordance_table, "universal", path, required=False)
    idle_affordance = _name(affordance_table, "idle", f"{path} [affordances]")
    placed = affordance_table.get("placed")
    complements = _table(affordance_table, "complements", path)
    _known(reward + universal, affordances, "affordance", f"{path} [affordances]")
    _known([idle_affordance], affordances, "affordance", f"{path} [affordances] idle")
    if placed is not None:
        _known([placed], affordances, "affordance", f"{path} [affordances] placed")
    _known([*complements, *complements.values()], affordances, "affordance", f"{path} complements")

    actions_table = _table(data, "actions", path)
    if not actions_table:
        raise WorldError(f'{path}: [actions] names no action (action = "affordance it activates")')
    _names({"actions": list(actions_table)}, "actions", path)
    actions = {a: (f or None) for a, f in actions_table.items()}
    _known([f for f in actions.values() if f], affordances, "affordance", f"{path} [actions]")

    labels_table = _table(data, "labels", path)
    idle_action = _name(labels_table, "idle_action", f"{path} [labels]")
    _known([idle_action], actions, "action", f"{path} [labels] idle_action")
    label_rules: dict[str, LabelRule] = {}
    for label, rule in _table(labels_table, "map", path).items():
        where = f"{path} [labels.map] {label}"
        if not isinstance(rule, dict) or "action" not in rule:
            raise WorldError(
                f'{where}: write {{ action = "...", objects = {{ type = "affordance" }} }}'
            )
        objects = rule.get("objects", {})
        _known([rule["action"]], actions, "action", where)
        _known(objects.values(), affordances, "affordance", where)
        label_rules[label] = LabelRule(rule["action"], dict(objects))

    intents = _names(data, "intents", path)
    intent_labels = _table(labels_table, "intents", path)
    _known(intent_labels.values(), intents, "intent", f"{path} [labels.intents]")

    object_types = _names(data, "object_types", path)
    for label, rule in label_rules.items():
        _known(rule.objects, object_types, "object type", f"{path} [labels.map] {label}")
    # an alias stands for one of the world's names: one that does not would pass every check
    # and then be refused where the name it was read as is looked up
    action_aliases = _table(data, "action_aliases", path)
    affordance_aliases = _table(data, "affordance_aliases", path)
    _known(action_aliases.values(), actions, "action", f"{path} [action_aliases]")
    _known(affordance_aliases.values(), affordances, "affordance", f"{path} [affordance_aliases]")
    ontology = tuple(folder / p for p in _names_or_paths(data, "ontology", path))
    for owl in ontology:
        if not owl.is_file():
            raise WorldError(f"{path}: ontology file {owl} does not exist")
    sample_table = _table(data, "sample", path)
    sample = folder / str(sample_table["path"]) if "path" in sample_table else None
    if sample is not None and not sample.exists():
        raise WorldError(f"{path}: [sample] path {sample} does not exist")
    rules_dir = folder / str(data.get("rules", "rules"))
    templates_dir = rules_dir if (rules_dir / "action.mln").is_file() else RULES_DIR
    return World(
        name=name,
        folder=folder,
        title=str(data.get("title", name)),
        intents=tuple(intents),
        object_types=tuple(sorted(object_types)),
        actions=actions,
        action_aliases=dict(action_aliases),
        affordances=tuple(affordances),
        reward_affordances=tuple(reward),
        universal_affordances=frozenset(universal),
        idle_affordance=idle_affordance,
        placed_affordance=placed,
        complements=dict(complements),
        affordance_aliases=dict(affordance_aliases),
        idle_action=idle_action,
        names_every_object=bool(labels_table.get("names_every_object", False)),
        trim_idle_ends=bool(labels_table.get("trim_idle_ends", False)),
        ontology=ontology,
        rules_dir=rules_dir,
        templates_dir=templates_dir,
        labels=label_rules,
        idle_labels=frozenset(_names(labels_table, "idle", path, required=False)),
        sample=sample.resolve() if sample is not None else None,
        sample_description=str(sample_table.get("description", "")),
        intent_labels=dict(intent_labels),
    )


def _names_or_paths(data: Mapping[str, Any], key: str, where: Path) -> list[str]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise WorldError(f"{where}: {key} must be a list of file names relative to the folder")
    return value


def bundled_worlds() -> list[str]:
    return sorted(p.parent.name for p in WORLDS_DIR.glob(f"*/{WORLD_FILE}"))


# the worlds read in this process, by name: a model records its world's name, which finds a
# world read from a user's folder (affirl serve --world DIR) as it finds a bundled one
_READ: dict[str, World] = {}


def load_world(name_or_folder: str | Path | World = DEFAULT_WORLD) -> World:
    """A bundled world by name (``cad120``, ``breakfast``), a world read from a folder
    before by its name, or the world of a folder."""
    if isinstance(name_or_folder, World):
        return name_or_folder
    text = str(name_or_folder)
    if text in _READ:
        return _READ[text]
    folder = WORLDS_DIR / text if text in bundled_worlds() else Path(text)
    if folder.is_dir():
        world = read_world(folder)
        known = _READ.get(world.name)
        if known is not None and known.folder != world.folder:
            raise WorldError(
                f"two worlds named {world.name!r}: {known.folder} and {world.folder}; "
                "rename one (its world.toml's name)"
            )
        return _READ.setdefault(world.name, world)
    hint = nearest(text, [*bundled_worlds(), *_READ])
    did_you_mean = f"; did you mean {hint!r}?" if hint else ""
    raise WorldError(
        f"unknown world {text!r}{did_you_mean} (known: "
        f"{', '.join(sorted({*bundled_worlds(), *_READ}))}; or a folder with a {WORLD_FILE})"
    )


def spec_of(world: World) -> str:
    """What names ``world`` in another process (a setting, the environment): a bundled
    world's name, else its folder."""
    return world.name if world.folder == (WORLDS_DIR / world.name).resolve() else str(world.folder)

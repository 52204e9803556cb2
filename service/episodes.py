"""Episode generation (paper section 5.2.2, phase 2): symbolic trajectories -> CA-MDP\\R.

Each step of a symbolic trajectory becomes a ``(state, action)`` pair of the conceptually
abstracted MDP and its reward features phi(s, a) come from the affordances the action
activates. An activation counts for what its object *is* and for what it *is doing*, which
plain affordance counts lose:

- below the symbolic level, the object's use, what O-PrO says its type offers
  (``Offers(containable,drinkable,movable,placeable,pourable):drinkable`` for a cup): what a
  cup is for is not what a medicine box is for, and a box is for what a medicine box is for.
  SCAE's trajectories carry each object's use from the Advisor; a feature space fitted on
  trajectories without them, or read from labels, has roles only;
- its *role*: the demonstration's key object (the one CAD-120 labels and lists first) or
  another object. Which object is the key is learned from the training demonstrations' own
  convention, by object type (:class:`KeyObjects`), so a demonstration whose objects are
  listed in another order is read the same way;
- the *order*: whether another object had already been put in place (placing makes the
  contact between objects that ends a manipulation) when the affordance activated; and, from
  labels, which action followed which (``then:placing>reaching``).

Below the symbolic level SCAE also observes, without the MLN's help, what happens to each
object from one state to the next (:func:`contact_events`): its contact with another object
made or broken, and holding when the demonstration ends (stacking against unstacking;
microwaving food, where the food goes in and stays, against taking food), a hand grasping or
releasing it, the object raised to the head (eating, drinking). These *events* are features of
their own, by class, role and order. Labels carry no relations, so a feature space for
trajectories without relations has none (:func:`space_for`); ``FeatureSpace(events=())``
(``affirl evaluate --no-contact-events``) leaves them out.

Affordance pairs that imply each other (pourto/pourable, scrubber/scrubbable, the paper's
assumption 1) and base actions whose object is not among the tracked ones (moving while the
key object stays stationary) activate the implied affordance on an anonymous other object.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from irl.camdp import CAMDP, TransitionConflictWarning
from service.domain import SegmentSummary, SymbolicStep, SymbolicTrajectory
from service.worlds import World, load_world

# The world's tables say which affordance a base action activates on the object it acts on
# (World.actions), which affordances imply each other (World.complements), what an object
# nothing is done to has (World.idle_affordance) and what the demonstrator's stopping is
# (World.idle_action, the end's action).
ANONYMOUS = "?"
# what a transition feature calls the start and the end of a demonstration
TRANSITION, START, END = "then", "start", "end"
KEY, OTHER = "key", "other"
CONTACT_MADE, CONTACT_BROKEN, IN_CONTACT_AT_END = "contact_made", "contact_broken", "contact_at_end"
GRASPED, RELEASED, RAISED_TO_HEAD = "grasped", "released", "raised_to_head"
# What SCAE sees happen to an object from one state to the next, without the MLN: its
# contact with another object made, broken or holding at the end; a hand's contact made or
# broken; the object come near the head (eating, drinking).
CONTACT_EVENTS: tuple[str, ...] = (
    CONTACT_MADE,
    CONTACT_BROKEN,
    IN_CONTACT_AT_END,
    GRASPED,
    RELEASED,
    RAISED_TO_HEAD,
)
NEAR_HEAD = frozenset({"touch", "near"})


Roles = Callable[[Iterable[str]], tuple[str, ...]]  # objects -> the roles they count for


@dataclass(frozen=True)
class Activation:
    role: str  # an O-PrO class, KEY or OTHER
    affordance: str
    after_other_placed: bool
    weight: float = 1.0  # the MLN's probability for inferred affordances


@dataclass(frozen=True)
class FeatureSpace:
    """Reward features: affordances and contact events, optionally split by object role and
    order, in a world (default: CAD-120's)."""

    # the world's names the features are of (not in the repr: a model's digest of its
    # feature space names the world apart)
    world: World = field(default_factory=load_world, repr=False)
    # the affordances counted (empty: the world's reward affordances)
    affordances: tuple[str, ...] = ()
    ordered: bool = True
    events: tuple[str, ...] = CONTACT_EVENTS
    # What the features call the objects an affordance activates on: their O-PrO class
    # (``Cup:drinkable``; the classes are fitted by :func:`space_for`) and their role, the
    # key object or another (``key:movable``). An activation counts for each. None: as the
    # level of the trajectories (:func:`space_for`).
    by_class: bool | None = None
    by_role: bool = True
    classes: tuple[str, ...] = ()
    # Features of consecutive steps (``then:placing>reaching``): the order of what is done,
    # which counts of affordances lose (stacking against unstacking). None: as the level.
    transitions: bool | None = None

    def __post_init__(self) -> None:
        if not self.affordances:
            object.__setattr__(self, "affordances", self.world.reward_affordances)

    @cached_property
    def roles(self) -> tuple[str, ...]:
        if not self.classes:
            return (KEY, OTHER)
        return (*self.classes, KEY, OTHER) if self.by_role else (*self.classes, OTHER)

    def roles_of(
        self, objects: Iterable[str], key_object: str | None, classes: Mapping[str, str]
    ) -> tuple[str, ...]:
        """The roles an activation on ``objects`` counts for: the O-PrO classes the space
        has among theirs, and ``key`` (the key object is among them) or ``other``; without
        roles, ``other`` when none of their classes is known (the anonymous object of an
        implied affordance has none)."""
        objects = set(objects)
        found = sorted({c for o in objects if (c := classes.get(o)) in self.classes})
        if self.by_role or not self.classes:
            return (*found, KEY if key_object in objects else OTHER)
        return tuple(found) or (OTHER,)

    @cached_property
    def kinds(self) -> tuple[str, ...]:
        """What a feature counts, before role and order: an affordance or a contact event."""
        return self.affordances + self.events

    @cached_property
    def names(self) -> tuple[str, ...]:
        if not self.ordered:
            return self.kinds + self.transition_names
        return (
            tuple(
                f"{role}:{kind}{'|after' if after else ''}"
                for role in self.roles
                for after in (False, True)
                for kind in self.kinds
            )
            + self.transition_names
        )

    @cached_property
    def transition_names(self) -> tuple[str, ...]:
        if not self.transitions:
            return ()
        return tuple(
            transition_name(before, action)
            for before in (START, *self.world.actions)
            for action in (*self.world.actions, END)
        )

    def with_transition(self, phi: np.ndarray, before: str | None, action: str) -> np.ndarray:
        """``phi`` with the feature of ``action`` following ``before`` (None: the first
        step) set, when the space has transitions."""
        if self.transitions:
            phi = phi.copy()
            phi[self.index[transition_name(before or START, action)]] = 1.0
        return phi

    def name(self, activation: Activation) -> str | None:
        if activation.affordance not in self.kinds:
            return None
        if not self.ordered:
            return activation.affordance
        suffix = "|after" if activation.after_other_placed else ""
        return f"{activation.role}:{activation.affordance}{suffix}"

    @cached_property
    def index(self) -> dict[str, int]:
        return {n: i for i, n in enumerate(self.names)}

    def vector(self, activations: Sequence[Activation]) -> np.ndarray:
        index = self.index
        phi = np.zeros(len(index))
        for act in activations:
            name = self.name(act)
            if name is not None:
                phi[index[name]] += act.weight
        return phi

    def affordance_of(self, feature: str) -> str:
        """The affordance (or contact event) a feature name is about (``key:movable|after`` ->
        ``movable``; a transition's is the action it leads to)."""
        return feature.split(":")[-1].split("|")[0].split(">")[-1]


def transition_name(before: str, action: str) -> str:
    return f"{TRANSITION}:{before}>{action}"


@dataclass(frozen=True)
class KeyObjects:
    """Which of a demonstration's objects is its key object, by object use (type without one).

    CAD-120 lists the object an activity is about (the one it labels) first: the microwave
    before the food, the bowl before the cereal box and the milk. ``strengths`` are that
    convention learned from training demonstrations with several objects, as Bradley-Terry
    log-strengths of the object uses (each such demonstration: its first object's use beats
    each other's). A demonstration's key object is its object of the strongest use; ties, and
    uses never seen (strength 0, where a use seen as often first as later is), keep the order
    the demonstration lists them in; with no strengths, its first object."""

    strengths: Mapping[str, float] = field(default_factory=dict)

    @classmethod
    def learn(
        cls, trajectories: Iterable[SymbolicTrajectory], *, tol: float = 1e-10, max_iter: int = 1000
    ) -> KeyObjects:
        comparisons = [
            (kinds[0], other)
            for kinds in (_kinds(t) for t in trajectories if len(t.objects) > 1)
            for other in kinds[1:]
            if other != kinds[0]
        ]
        names = sorted({t for pair in comparisons for t in pair})
        if not names:
            return cls()
        index = {t: i for i, t in enumerate(names)}
        n = len(names)
        wins = np.zeros((n, n))
        for winner, loser in comparisons:
            wins[index[winner], index[loser]] += 1
        games = wins + wins.T
        # A win and a loss against a reference type of strength 1 keep a type that is always
        # (or never) first finite, and put unseen types at the reference.
        won = wins.sum(axis=1) + 1
        strength = np.ones(n)
        for _ in range(max_iter):  # Hunter's (2004) minorise-maximise iteration
            pair = games / (strength[:, None] + strength[None, :])
            updated = won / (pair.sum(axis=1) + 2 / (strength + 1))
            done = np.max(np.abs(np.log(updated) - np.log(strength))) < tol
            strength = updated
            if done:
                break
        return cls({t: round(float(np.log(v)), 9) for t, v in zip(names, strength, strict=True)})

    def of(self, trajectory: SymbolicTrajectory, idle: str) -> str | None:
        """The key object of ``trajectory`` (``idle``: the affordance of an object nothing is
        done to, its world's)."""
        objects = list(trajectory.objects)
        if not objects:
            return None
        kinds = dict(zip(objects, _kinds(trajectory), strict=True))
        acted = _first_acted(trajectory, idle)
        # of the strongest use, the one acted on first: what is done, not the order the
        # objects are listed in (nor their ids), decides between objects of one use
        return max(
            objects,
            key=lambda o: (
                self.strengths.get(kinds[o], 0.0),
                -acted.get(o, len(trajectory.steps)),
                kinds[o],
                trajectory.objects[o],
            ),
        )


def _first_acted(trajectory: SymbolicTrajectory, idle: str) -> dict[str, int]:
    """Each object's first step that gives it an affordance (its label's or its inferred
    most probable one) other than the ``idle`` one."""
    first: dict[str, int] = {}
    for i, step in enumerate(trajectory.steps):
        for obj, affordance in step.affordances.items():
            if affordance != idle and obj not in first:
                first[obj] = i
    return first


def _kinds(trajectory: SymbolicTrajectory) -> list[str]:
    """What the key-object convention is learned over, object by object: its use when the
    trajectory says it (so a cup and a glass, of the same use, are one to it), else its type."""
    return [trajectory.classes.get(o, kind) for o, kind in trajectory.objects.items()]


@dataclass(frozen=True)
class EpisodeState:
    """A CA-MDP state: SCAE's symbolic state plus what the trajectory has done so far.

    ``progress`` is the set of features activated so far (sorted) and ``repeat`` counts
    earlier visits of the same situation in this trajectory, so a repeated cycle (pouring
    twice) is a new state and transitions stay deterministic.
    """

    summary: Hashable
    previous_action: str | None
    progress: tuple[str, ...]
    repeat: int
    focus: tuple[str, ...]  # roles of the object the previous activation was on (the
    # alternatives act on it)
    focus_after: bool


def step_activations(step: SymbolicStep, world: World) -> list[tuple[str, str]]:
    """(object, affordance) pairs a step activates, implied ones included."""
    pairs = [(o, a) for o, a in step.affordances.items() if a != world.idle_affordance]
    present = {a for _, a in pairs}
    for _, aff in list(pairs):
        implied = world.complements.get(aff)
        if implied and implied not in present:
            pairs.append((ANONYMOUS, implied))
            present.add(implied)
    canonical = world.canonical_affordance(step.action)
    if canonical and canonical not in present:
        pairs.append((ANONYMOUS, canonical))
    return pairs


def acting(steps: Sequence[SymbolicStep], world: World) -> Sequence[SymbolicStep]:
    """``steps`` without the idle ones at either end (the world's idle action, activating
    nothing) in a world whose labels say they are no choice of the demonstrator's
    (``World.trim_idle_ends``: nothing done yet, or any more), so the answer does not change
    with how long a camera ran before or after the act, or whether its annotator labelled
    that time. A trajectory idle throughout keeps its steps."""
    if not world.trim_idle_ends:
        return steps
    start, end = 0, len(steps)
    while start < end and _idle(steps[start], world):
        start += 1
    while end > start and _idle(steps[end - 1], world):
        end -= 1
    return steps[start:end] or steps


def _idle(step: SymbolicStep, world: World) -> bool:
    return step.action == world.idle_action and not step_activations(step, world)


def _activations(
    pairs: Iterable[tuple[str, str, float]], roles: Roles, placed: set[str]
) -> list[Activation]:
    """(object, affordance, weight) triples as activations, one for each of the object's
    roles."""
    return [
        Activation(r, aff, bool(placed - {obj}), weight)
        for obj, aff, weight in pairs
        for r in roles({obj})
    ]


def _soft(step: SymbolicStep, roles: Roles, placed: set[str], world: World) -> list[Activation]:
    """Inferred affordances as expected activations: each object contributes every
    affordance with the MLN's probability, so an uncertain inference is not rounded to its
    most probable label (mostly the idle ``stationary``) and lost."""
    implied = [(o, a, 1.0) for o, a in step_activations(step, world) if o == ANONYMOUS]
    soft = [
        (obj, aff, p)
        for obj, marginals in (step.affordance_marginals or {}).items()
        for aff, p in marginals.items()
        if aff != world.idle_affordance and p > 0
    ]
    return _activations(soft + implied, roles, placed)


def contact_events(
    summary: SegmentSummary | None,
    roles: Roles,
    made_before: bool,
    *,
    previous: SegmentSummary | None = None,
    at_end: bool = False,
) -> list[Activation]:
    """The events a state makes (or, ``at_end``, the contacts between objects holding when
    the demonstration ends), by the ``roles`` of the objects they happen to.

    A state's contact between objects is whether the object touches another for most of the
    state, its hand contact whether the nearest hand touches it at some frame, and it is at
    the head when the head comes near it; a contact is made (broken) where it holds in this
    state and not in the ``previous`` one (or the reverse). Comparing whole states, not the
    frames at their edges, keeps the events when a state's edge and a contact's change are a
    few frames apart (SCAE cuts states where any relation changes, after removing flicker).
    The first state makes and breaks nothing."""
    if summary is None:
        return []

    def holding(state: SegmentSummary) -> dict[str, set[str]]:
        objects = state.objects.items()
        return {
            "object": {o for o, s in objects if s.touches_object},
            "hand": {o for o, s in objects if s.hand_nearest == "touch"},
            "head": {o for o, s in objects if s.head_nearest in NEAR_HEAD},
        }

    now = holding(summary)
    if at_end:
        changed = {IN_CONTACT_AT_END: now["object"]}
    elif previous is None:
        return []
    else:
        was = holding(previous)
        changed = {
            CONTACT_MADE: now["object"] - was["object"],
            CONTACT_BROKEN: was["object"] - now["object"],
            GRASPED: now["hand"] - was["hand"],
            RELEASED: was["hand"] - now["hand"],
            RAISED_TO_HEAD: now["head"] - was["head"],
        }
    return [
        Activation(r, event, made_before)
        for event, objects in changed.items()
        if objects
        for r in roles(objects)
    ]


def _steps(
    trajectory: SymbolicTrajectory, space: FeatureSpace, key_object: str | None
) -> list[tuple[EpisodeState, str, np.ndarray]]:
    placed: set[str] = set()
    seen: dict[tuple, int] = {}
    progress: set[str] = set()
    contact_made = False
    focus, previous = key_object or ANONYMOUS, None
    before: SegmentSummary | None = None
    out = []

    world = space.world

    def roles(objects: Iterable[str]) -> tuple[str, ...]:
        return space.roles_of(objects, key_object, trajectory.classes)

    steps = acting(trajectory.steps, world)
    for step in steps:
        focus_after = bool(placed - {focus})
        situation = (
            step.summary.key() if step.summary else None,
            previous,
            tuple(sorted(progress)),
            focus,
            focus_after,
        )
        repeat = seen.get(situation, 0)
        seen[situation] = repeat + 1
        state = EpisodeState(
            situation[0], previous, situation[2], repeat, roles({focus}), focus_after
        )
        pairs = step_activations(step, world)
        acts = _activations([(o, a, 1.0) for o, a in pairs], roles, placed)
        contacts = (
            contact_events(step.summary, roles, contact_made, previous=before)
            if space.events
            else []
        )
        phi = space.vector(
            (_soft(step, roles, placed, world) if step.affordance_marginals else acts) + contacts
        )
        out.append((state, step.action, space.with_transition(phi, previous, step.action)))
        progress |= {n for n in map(space.name, acts + contacts) if n}
        contact_made |= any(c.affordance == CONTACT_MADE for c in contacts)
        placed |= {o for o, a in pairs if a == world.placed_affordance}
        if pairs:
            # the key object when it is acted on: the focus then does not depend on the
            # order the step lists its objects' affordances in
            objects = [o for o, _ in pairs]
            focus = key_object if key_object in objects else objects[0]
        previous = step.action
        before = step.summary
    if out and trajectory.complete:
        # The end of a demonstration is a choice too: the demonstrator stops (does nothing
        # more) where another intent would go on, e.g. arranging vs unstacking.
        focus_after = bool(placed - {focus})
        end = EpisodeState(None, previous, tuple(sorted(progress)), 0, roles({focus}), focus_after)
        last = steps[-1].summary
        at_end = contact_events(last, roles, contact_made, at_end=True) if space.events else []
        out.append(
            (end, world.idle_action, space.with_transition(space.vector(at_end), previous, END))
        )
    return out


def observed_part(trajectory: SymbolicTrajectory, n_steps: int, world: World) -> SymbolicTrajectory:
    """What is seen of ``trajectory`` after its first ``n_steps`` steps, as a demonstration
    still going on. In a world whose labels name every object a step acts on
    (``World.names_every_object``, Breakfast's) the labels are also all that makes its
    objects known, so a labelled part has only the objects its steps have named so far: the
    milk a breakfast pours at its end is not in sight at its start."""
    steps = trajectory.steps[:n_steps]
    if not (world.names_every_object and trajectory.level == "symbolic"):
        return replace(trajectory, steps=steps, complete=False)
    named = {o for step in steps for o in step.affordances}
    return replace(
        trajectory,
        steps=steps,
        complete=False,
        objects={o: t for o, t in trajectory.objects.items() if o in named},
        classes={o: c for o, c in trajectory.classes.items() if o in named},
    )


def reads_labels(trajectories: Sequence[SymbolicTrajectory]) -> bool:
    """Whether every trajectory is read from labelled segments (the symbolic level)."""
    return all(t.level == "symbolic" for t in trajectories)


def space_for(trajectories: Sequence[SymbolicTrajectory], space: FeatureSpace) -> FeatureSpace:
    """``space`` as it applies to ``trajectories``: without contact events when no step has
    relations to see them in (labelled segments only), where they would always be 0; by the
    O-PrO classes of the trajectories' objects when the space is ``by_class`` (by key and
    other objects when no trajectory says its objects' classes).

    What the space leaves to the level (None): from labels, the objects count by role only
    and consecutive steps are features. A label names one object of a step (CAD-120 labels
    only object 1), so an object's type in labels says which object a person happened to
    pick up, not what was done with it: a person is free to pick up a box, and the same
    intent must be read whichever object of the same use they chose. Below the labels, where
    the MLN infers every object's affordances, the classes carry what the inferences miss."""
    from_labels = reads_labels(trajectories)
    # a world whose labels name every object a step acts on (Breakfast's put_egg2plate) says
    # what was done with each, so its labels count by the objects' use too
    by_use = not from_labels or space.world.names_every_object
    space = replace(
        space,
        by_class=by_use if space.by_class is None else space.by_class,
        transitions=from_labels if space.transitions is None else space.transitions,
    )
    if space.events and not any(step.summary for t in trajectories for step in t.steps):
        space = replace(space, events=())
    if space.by_class:
        classes = tuple(sorted({c for t in trajectories for c in t.classes.values()}))
        space = replace(
            space, by_class=bool(classes), classes=classes, by_role=space.by_role or not classes
        )
    return space


def fit_layout(
    trajectories: Sequence[SymbolicTrajectory], space: FeatureSpace
) -> tuple[FeatureSpace, KeyObjects]:
    """What a learner fits on its training trajectories besides the weights: the feature
    space as it applies to them (:func:`space_for`) and their key objects' convention."""
    return space_for(trajectories, space), KeyObjects.learn(trajectories)


@dataclass
class Episodes:
    """The CA-MDP of a set of trajectories and each trajectory's (state, action) indices."""

    mdp: CAMDP
    demos: list[list[tuple[int, int]]]
    space: FeatureSpace


def build_episodes(
    trajectories: Sequence[SymbolicTrajectory],
    space: FeatureSpace,
    gamma: float = 0.9,
    keys: KeyObjects | None = None,
) -> Episodes:
    """CA-MDP\\R over the trajectories' states: observed transitions, the observed
    activations as features of the demonstrated actions, and for every other action the
    affordance it would activate on the object in focus; the actions are the world's.
    ``keys`` tells each trajectory's key object (default: its first)."""
    keys = keys or KeyObjects()
    world = space.world
    observed: dict[tuple[EpisodeState, str], np.ndarray] = {}
    steps_of: list[list[tuple]] = []
    for trajectory in trajectories:
        steps = _steps(trajectory, space, keys.of(trajectory, world.idle_affordance))
        for state, action, phi in steps:
            observed.setdefault((state, action), phi)
        next_states = [s for s, _, _ in steps[1:]] + [None]
        steps_of.append([(s, a, n) for (s, a, _), n in zip(steps, next_states, strict=True)])

    # what an action not taken would activate depends on these of its state alone, and
    # states share them (every state after the same action on the same object)
    unobserved: dict[tuple[tuple[str, ...], bool, str | None, str], np.ndarray] = {}

    def feature_fn(state: EpisodeState, action: str) -> np.ndarray:
        if (state, action) in observed:
            return observed[(state, action)]
        key = (state.focus, state.focus_after, state.previous_action, action)
        if key not in unobserved:
            canonical = world.canonical_affordance(action)
            activations = (
                [Activation(r, canonical, state.focus_after) for r in state.focus]
                if canonical
                else []
            )
            unobserved[key] = space.with_transition(
                space.vector(activations), state.previous_action, action
            )
        return unobserved[key]

    with warnings.catch_warnings():
        # With base actions as the action set, the same action in the same state can
        # activate different affordances in different demonstrations; the first is kept and
        # the count stays in mdp.n_conflicts.
        warnings.simplefilter("ignore", TransitionConflictWarning)
        mdp = CAMDP.from_trajectories(
            [t for t in steps_of if t], tuple(world.actions), feature_fn, space.names, gamma=gamma
        )
    return Episodes(mdp, [mdp.encode(t) for t in steps_of], space)

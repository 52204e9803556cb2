from dataclasses import replace

import numpy as np

from service.domain import ObjectSummary, SegmentSummary, SymbolicStep, SymbolicTrajectory
from service.episodes import (
    ANONYMOUS,
    CONTACT_EVENTS,
    FeatureSpace,
    KeyObjects,
    build_episodes,
    observed_part,
    space_for,
    step_activations,
)
from service.scae.engine import SCAE
from service.worlds import load_world

WORLD = load_world()
IDLE = WORLD.idle_affordance
REWARD_AFFORDANCES = WORLD.reward_affordances


def step(action, **affordances):
    return SymbolicStep(0, 1, action, affordances, "label")


def test_activations_include_implied_affordances():
    assert step_activations(step("moving", o1="stationary"), WORLD) == [(ANONYMOUS, "movable")]
    assert step_activations(step("moving", o1="movable"), WORLD) == [("o1", "movable")]
    # a scrubbed object implies a scrubber acting on it (the paper's assumption 1)
    scrubbing = step_activations(step("scrubbing", o1="scrubbable"), WORLD)
    assert (ANONYMOUS, "scrubber") in scrubbing
    assert step_activations(step("null", o1="stationary"), WORLD) == []


def test_paper_feature_space_is_the_nine_affordances():
    assert FeatureSpace(ordered=False, events=()).names == REWARD_AFFORDANCES
    assert len(FeatureSpace(events=()).names) == 4 * len(REWARD_AFFORDANCES)


def _features(demo, space):
    episodes = build_episodes([SCAE().trajectory(demo)], space)
    s, a = np.array(episodes.demos[0]).T
    visited = episodes.mdp.features[s, a].sum(axis=0)
    return {n for n, v in zip(space.names, visited, strict=True) if v}


def test_order_separates_stacking_from_unstacking(sample):
    space = FeatureSpace()
    # Subject 1's labels: stacking puts the key object on others already placed, unstacking
    # places others after (Subject 3 moves the labelled object first in both)
    subject1 = [d for d in sample if d.subject == "Subject1"]
    stacking = [_features(d, space) for d in subject1 if d.intent == "stacking_objects"]
    unstacking = [_features(d, space) for d in subject1 if d.intent == "unstacking_objects"]
    assert all("key:placeable|after" in f for f in stacking)
    assert not any("key:placeable|after" in f for f in unstacking)
    assert all("other:placeable|after" in f for f in unstacking)


def test_episodes_end_with_the_demonstrator_stopping(sample):
    demo = next(d for d in sample if d.intent == "picking_objects")
    episodes = build_episodes([SCAE().trajectory(demo)], FeatureSpace())
    demo_pairs = episodes.demos[0]
    assert len(demo_pairs) == len(demo.segments) + 1
    last_state, last_action = demo_pairs[-1]
    assert episodes.mdp.actions[last_action] == load_world().idle_action
    assert episodes.mdp.next_state[last_state, last_action] == -1


def test_a_demonstration_still_going_on_has_no_stop(sample):
    """A part (an early recognition's, a stream's before its end) ends where observing
    stopped: the demonstrator chose no end."""
    demo = next(d for d in sample if d.intent == "picking_objects")
    seen = replace(SCAE().trajectory(demo), complete=False)
    episodes = build_episodes([seen], FeatureSpace())
    assert len(episodes.demos[0]) == len(demo.segments)
    actions = [episodes.mdp.actions[a] for _, a in episodes.demos[0]]
    assert actions == [segment.action for segment in demo.segments]  # and no stop after them


def test_alternatives_activate_the_canonical_affordance(sample):
    demo = next(d for d in sample if d.intent == "picking_objects")
    space = FeatureSpace()
    episodes = build_episodes([SCAE().trajectory(demo)], space)
    mdp = episodes.mdp
    s0 = episodes.demos[0][0][0]
    opening = mdp.features[s0, mdp.action_index("opening")]
    assert opening[space.names.index("key:openable")] == 1.0
    assert mdp.next_state[s0, mdp.action_index("opening")] == -1  # never observed


def _contacts(start: int, touching: bool) -> SegmentSummary:
    """Two objects whose hand relations stay the same and that touch each other for most of
    the state or not. No contact changes between the state's first and last frames (as when a
    state's edge and a contact's change are a few frames apart): events must not need that."""

    def obj() -> ObjectSummary:
        return ObjectSummary(
            "near", "near", "near", "far", False, False, False, False, touching, False, False
        )

    return SegmentSummary(start, start + 9, {"o1": obj(), "o2": obj()})


def _visited(trajectory: SymbolicTrajectory, space: FeatureSpace) -> dict[str, float]:
    episodes = build_episodes([trajectory], space)
    s, a = np.array(episodes.demos[0]).T
    return {
        n: v for n, v in zip(space.names, episodes.mdp.features[s, a].sum(axis=0), strict=True) if v
    }


def test_contact_events_are_reward_features_made_and_broken_between_states():
    def trajectory(*summaries: SegmentSummary) -> SymbolicTrajectory:
        steps = tuple(
            SymbolicStep(s.start, s.end, "moving", {"o1": "stationary"}, "inference", summary=s)
            for s in summaries
        )
        return SymbolicTrajectory("t", "qualitative", {"o1": "plate", "o2": "plate"}, steps)

    stack = trajectory(_contacts(0, False), _contacts(10, True))
    unstack = trajectory(_contacts(0, True), _contacts(10, False))
    space = FeatureSpace()
    assert space.events == CONTACT_EVENTS
    assert len(space.names) == 4 * (len(REWARD_AFFORDANCES) + len(CONTACT_EVENTS))
    made, broken = _visited(stack, space), _visited(unstack, space)
    # the key object (o1) takes part in the contact: its role is "key"; the contact holds at
    # the end of the stack, after one was made
    assert {"key:contact_made", "key:contact_at_end|after"} <= set(made)
    assert "key:contact_broken" in broken and not any("made" in n or "end" in n for n in broken)
    # a contact that holds from the first state on is no event until the end
    resting = _visited(trajectory(_contacts(0, True), _contacts(10, True)), space)
    assert [n for n in resting if "contact" in n] == ["key:contact_at_end"]
    # without contact events the same trajectories differ in nothing
    affordances_only = FeatureSpace(events=())
    assert _visited(stack, affordances_only) == _visited(unstack, affordances_only)


def test_a_hand_grasping_and_releasing_and_an_object_at_the_head_are_events():
    def held(start: int, hand: str, head: str) -> SegmentSummary:
        return SegmentSummary(
            start,
            start + 9,
            {
                "o1": ObjectSummary(
                    hand, hand, hand, head, False, False, False, False, False, False, False
                )
            },
        )

    steps = tuple(
        SymbolicStep(s.start, s.end, "moving", {"o1": "stationary"}, "inference", summary=s)
        for s in (
            held(0, "far", "far"),
            held(10, "touch", "far"),
            held(20, "touch", "near"),
            held(30, "near", "far"),
        )
    )
    cup = SymbolicTrajectory("t", "qualitative", {"o1": "cup"}, steps, classes={"o1": "Cup"})
    space = space_for([cup], FeatureSpace())
    visited = _visited(cup, space)
    # each event counts for the object's O-PrO class and for its role
    assert {"Cup:grasped", "key:grasped", "Cup:raised_to_head", "Cup:released"} <= set(visited)
    assert visited["Cup:grasped"] == visited["Cup:released"] == 1.0
    assert not any("contact" in n for n in visited)  # no contact between objects


def test_a_space_for_labelled_trajectories_has_no_contact_events(sample):
    labelled = [SCAE().trajectory(d) for d in sample if d.segments][:3]
    # labels alone count objects by role (key and other) and consecutive steps
    assert space_for(labelled, FeatureSpace()) == FeatureSpace(
        events=(), by_class=False, transitions=True
    )
    with_relations = SymbolicTrajectory(
        "t",
        "qualitative",
        {"o1": "plate"},
        (SymbolicStep(0, 9, "moving", {"o1": "movable"}, "inference", summary=_contacts(0, True)),),
        classes={"o1": "Plate"},
    )
    fitted = space_for([*labelled, with_relations], FeatureSpace())
    # relations below the labels: classes, no transitions
    assert fitted == FeatureSpace(classes=("Plate",), by_class=True, transitions=False)
    assert {"Plate:movable", "key:movable", "other:contact_made|after"} <= set(fitted.names)
    by_class_only = space_for([with_relations], FeatureSpace(by_role=False))
    assert by_class_only.roles == ("Plate", "other")


def test_key_objects_are_learned_by_type_from_the_order_demonstrations_list_them_in():
    def listing(*types):
        return SymbolicTrajectory(
            "t", "symbolic", {f"o{i + 1}": t for i, t in enumerate(types)}, (step("null"),)
        )

    keys = KeyObjects.learn(
        [
            listing("microwave", "bowl"),
            listing("microwave", "cup"),
            listing("bowl", "box", "milk"),
            listing("bowl", "milk"),
            listing("cup"),
        ]
    )
    # a demonstration's one object says nothing of an order
    assert set(keys.strengths) == {"microwave", "bowl", "cup", "box", "milk"}
    strength = keys.strengths
    # first where it is listed, though the bowl is listed after the microwave
    assert strength["microwave"] > strength["bowl"] > 0 > strength["box"] > strength["milk"]
    # lost once, like the box, but to a stronger type: a smaller loss of strength
    assert strength["box"] < strength["cup"] < 0
    assert keys.of(listing("cup", "microwave"), IDLE) == "o2"
    assert keys.of(listing("milk", "box", "bowl"), IDLE) == "o3"
    # one comparison against many: the types it never met are ordered through the others
    assert keys.of(listing("box", "microwave"), IDLE) == "o2"
    # a type never seen is below one seen first more often than not
    assert (
        keys.of(listing("plate", "bowl"), IDLE) == "o2"
        and keys.of(listing("plate", "milk"), IDLE) == "o1"
    )
    assert keys.of(listing("bowl", "bowl"), IDLE) == "o1"
    # with no strengths, not the order listed either (nor the ids): by what the objects are
    assert KeyObjects().of(listing("cup", "microwave"), IDLE) == "o2"
    assert KeyObjects().of(listing("microwave", "cup"), IDLE) == "o1"
    assert KeyObjects().of(SymbolicTrajectory("t", "symbolic", {}, ()), IDLE) is None
    assert KeyObjects.learn([listing("cup")]) == KeyObjects()


def test_among_objects_of_one_use_the_key_is_the_first_acted_on_whatever_the_order():
    """Objects of one use (a cup and a glass) are one to the convention; which is the key
    is what the demonstration does first with one of them, not the list's order or ids."""
    use = "Offers(containable,pourto)"

    def poured(objects: dict[str, str], first: str) -> SymbolicTrajectory:
        steps = (SymbolicStep(0, 5, "pouring", {first: "pourto"}, "label"),)
        return SymbolicTrajectory(
            "t", "symbolic", objects, steps, classes=dict.fromkeys(objects, use)
        )

    keys = KeyObjects.learn([poured({"a": "cup", "b": "glass"}, "a")])
    assert keys.strengths == {}  # one use: nothing to order
    for objects in ({"a": "cup", "b": "glass"}, {"b": "glass", "a": "cup"}):
        assert keys.of(poured(objects, "b"), IDLE) == "b"
        assert keys.of(poured(objects, "a"), IDLE) == "a"


def test_the_key_object_decides_the_role_of_its_features(sample):
    demo = next(d for d in sample if d.intent == "taking_food")  # microwave, then the food
    trajectory = SCAE().trajectory(demo)
    space = FeatureSpace(events=())
    listed = _visited_pairs(trajectory, space, KeyObjects())
    food_first = _visited_pairs(trajectory, space, KeyObjects({demo.objects[1].type: 1.0}))
    assert "key:openable" in listed and "other:openable" not in listed
    assert "other:openable" in food_first and "key:openable" not in food_first


def _visited_pairs(trajectory, space, keys):
    episodes = build_episodes([trajectory], space, keys=keys)
    s, a = np.array(episodes.demos[0]).T
    visited = episodes.mdp.features[s, a].sum(axis=0)
    return {n for n, v in zip(space.names, visited, strict=True) if v}


def _breakfast_trajectory() -> SymbolicTrajectory:
    return SymbolicTrajectory(
        "P01_cereals",
        "symbolic",
        {"bowl": "bowl", "cereals": "cereals", "milk": "milk"},
        (
            step("taking", bowl="movable"),
            step("pouring", cereals="pourable"),
            step("pouring", milk="pourable"),
        ),
        classes={"bowl": "Offers(a)", "cereals": "Offers(b)", "milk": "Offers(c)"},
    )


def test_a_labelled_part_has_only_the_objects_its_labels_named_where_labels_name_them_all():
    # Breakfast's objects are known from its labels alone: the milk poured last is not in
    # sight after the first step
    full = _breakfast_trajectory()
    part = observed_part(full, 2, load_world("breakfast"))
    assert not part.complete and part.steps == full.steps[:2]
    assert part.objects == {"bowl": "bowl", "cereals": "cereals"}
    assert set(part.classes) == {"bowl", "cereals"}
    # CAD-120 lists a demonstration's objects apart from its labels: a part keeps them all
    kept = observed_part(full, 2, WORLD)
    assert kept.objects == full.objects and kept.classes == full.classes and not kept.complete

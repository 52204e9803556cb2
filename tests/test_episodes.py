import numpy as np

from service.episodes import (
    ANONYMOUS,
    END_ACTION,
    FeatureSpace,
    build_episodes,
    step_activations,
)
from service.scae.engine import SCAE
from service.scae.trajectory import SymbolicStep
from service.vocabulary import REWARD_AFFORDANCES


def step(action, **affordances):
    return SymbolicStep(0, 1, action, affordances, "label")


def test_activations_include_implied_affordances():
    assert step_activations(step("moving", o1="stationary")) == [(ANONYMOUS, "movable")]
    assert step_activations(step("moving", o1="movable")) == [("o1", "movable")]
    # a scrubbed object implies a scrubber acting on it (the paper's assumption 1)
    assert (ANONYMOUS, "scrubber") in step_activations(step("scrubbing", o1="scrubbable"))
    assert step_activations(step("null", o1="stationary")) == []


def test_paper_feature_space_is_the_nine_affordances():
    assert FeatureSpace(ordered=False).names == REWARD_AFFORDANCES
    assert len(FeatureSpace().names) == 4 * len(REWARD_AFFORDANCES)


def _features(demo, space):
    episodes = build_episodes([SCAE().trajectory(demo)], space)
    s, a = np.array(episodes.demos[0]).T
    visited = episodes.mdp.features[s, a].sum(axis=0)
    return {n for n, v in zip(space.names, visited, strict=True) if v}


def test_order_separates_stacking_from_unstacking(sample):
    space = FeatureSpace()
    stacking = [_features(d, space) for d in sample if d.intent == "stacking_objects"]
    unstacking = [_features(d, space) for d in sample if d.intent == "unstacking_objects"]
    # stacking puts the key object on others already placed; unstacking places others after
    assert all("key:placeable|after" in f for f in stacking)
    assert not any("key:placeable|after" in f for f in unstacking)
    assert all("other:placeable|after" in f for f in unstacking)


def test_episodes_end_with_the_demonstrator_stopping(sample):
    demo = next(d for d in sample if d.intent == "picking_objects")
    episodes = build_episodes([SCAE().trajectory(demo)], FeatureSpace())
    demo_pairs = episodes.demos[0]
    assert len(demo_pairs) == len(demo.segments) + 1
    last_state, last_action = demo_pairs[-1]
    assert episodes.mdp.actions[last_action] == END_ACTION
    assert episodes.mdp.next_state[last_state, last_action] == -1


def test_alternatives_activate_the_canonical_affordance(sample):
    demo = next(d for d in sample if d.intent == "picking_objects")
    space = FeatureSpace()
    episodes = build_episodes([SCAE().trajectory(demo)], space)
    mdp = episodes.mdp
    s0 = episodes.demos[0][0][0]
    opening = mdp.features[s0, mdp.action_index("opening")]
    assert opening[space.names.index("key:openable")] == 1.0
    assert mdp.next_state[s0, mdp.action_index("opening")] == -1  # never observed

"""Tests of the deterministic CA-MDP\\R (irl.camdp)."""

from __future__ import annotations

import warnings
from collections.abc import Hashable

import numpy as np
import pytest

from irl.camdp import CAMDP, TransitionConflictWarning

ACTIONS = ("reach", "move", "place")
NAMES = ("reachable", "movable", "placeable")


def phi(state: Hashable, action: str) -> np.ndarray:
    # what the action would activate: one-hot on the action, scaled by a state property
    scale = 2.0 if state == "held" else 1.0
    return scale * np.array([action == "reach", action == "move", action == "place"], float)


TRAJECTORIES = [
    [
        ("idle", "reach", "near"),
        ("near", "reach", "held"),
        ("held", "move", "moved"),
        ("moved", "place", None),
    ],
    [("near", "reach", "held"), ("held", "place", "idle")],
]


def build(**kwargs: object) -> CAMDP:
    return CAMDP.from_trajectories(TRAJECTORIES, ACTIONS, phi, NAMES, **kwargs)


def test_states_in_first_appearance_order_including_next_states() -> None:
    mdp = build()
    assert mdp.states == ("idle", "near", "held", "moved")
    assert (mdp.n_states, mdp.n_actions, mdp.n_features) == (4, 3, 3)
    assert mdp.gamma == 0.9


def test_observed_transitions_and_unobserved_go_to_exit() -> None:
    mdp = build(gamma=0.5)
    s, a = mdp.state_index, mdp.action_index
    assert mdp.next_state[s("idle"), a("reach")] == s("near")
    assert mdp.next_state[s("held"), a("move")] == s("moved")
    assert mdp.next_state[s("held"), a("place")] == s("idle")
    assert mdp.next_state[s("moved"), a("place")] == -1  # demonstration ended (None)
    assert mdp.next_state[s("idle"), a("move")] == -1  # never observed
    assert np.count_nonzero(mdp.next_state >= 0) == 4
    assert mdp.n_conflicts == 0
    assert mdp.gamma == 0.5


def test_features_cover_every_pair_including_unobserved() -> None:
    mdp = build()
    for i, state in enumerate(mdp.states):
        for j, action in enumerate(mdp.actions):
            np.testing.assert_array_equal(mdp.features[i, j], phi(state, action))
    assert mdp.features.shape == (4, 3, 3)


def test_conflicting_observation_keeps_first_and_is_counted() -> None:
    trajs = [[("a", "move", "b")], [("a", "move", "c")], [("a", "move", "b")]]
    with pytest.warns(TransitionConflictWarning, match="1 observed transition"):
        mdp = CAMDP.from_trajectories(trajs, ACTIONS, phi, NAMES)
    assert mdp.n_conflicts == 1
    assert mdp.states == ("a", "b", "c")
    assert mdp.next_state[0, mdp.action_index("move")] == 1


def test_no_warning_without_conflict() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        build()


def test_encode_maps_pairs_and_accepts_pairs_or_steps() -> None:
    mdp = build()
    assert mdp.encode(TRAJECTORIES[0]) == [(0, 0), (1, 0), (2, 1), (3, 2)]
    assert mdp.encode([("held", "place")]) == [(2, 2)]


@pytest.mark.parametrize(
    ("step", "needle"),
    [(("nowhere", "reach"), "unknown state 'nowhere'"), (("idle", "jump"), "unknown action")],
)
def test_encode_unknown_raises_keyerror(step: tuple[str, str], needle: str) -> None:
    mdp = build()
    with pytest.raises(KeyError, match=needle) as err:
        mdp.encode([("idle", "reach"), step])
    assert "step 1" in str(err.value)


def test_unknown_action_in_trajectory() -> None:
    with pytest.raises(KeyError, match="unknown action 'jump'"):
        CAMDP.from_trajectories([[("a", "jump", None)]], ACTIONS, phi, NAMES)


def test_bad_feature_fn_shape() -> None:
    with pytest.raises(ValueError, match="expected \\(2,\\)"):
        CAMDP.from_trajectories(TRAJECTORIES, ACTIONS, phi, NAMES[:2])


def test_empty_trajectories_rejected() -> None:
    with pytest.raises(ValueError, match="no demonstrated steps"):
        CAMDP.from_trajectories([[]], ACTIONS, phi, NAMES)


def test_immutable_and_read_only() -> None:
    mdp = build()
    with pytest.raises(AttributeError):
        mdp.gamma = 0.1  # type: ignore[misc]
    with pytest.raises(ValueError):
        mdp.features[0, 0, 0] = 5.0
    with pytest.raises(ValueError):
        mdp.next_state[0, 0] = 1


def _direct(**overrides: object) -> CAMDP:
    kwargs: dict[str, object] = {
        "states": ("x", "y"),
        "actions": ("a",),
        "next_state": np.array([[1], [-1]]),
        "features": np.zeros((2, 1, 2)),
        "feature_names": ("f", "g"),
        "gamma": 0.9,
    }
    kwargs.update(overrides)
    return CAMDP(**kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("overrides", "needle"),
    [
        ({"next_state": np.array([[1, 0], [0, 0]])}, "next_state has shape"),
        ({"next_state": np.array([[2], [0]])}, "must be in"),
        ({"features": np.zeros((2, 1, 3))}, "features has shape"),
        ({"features": np.full((2, 1, 2), np.nan)}, "finite"),
        ({"gamma": 1.0}, "gamma"),
        ({"states": ("x", "x")}, "states must be unique"),
        ({"feature_names": ("f", "f")}, "feature_names must be unique"),
    ],
)
def test_validation(overrides: dict[str, object], needle: str) -> None:
    with pytest.raises(ValueError, match=needle):
        _direct(**overrides)


def test_direct_construction_ok() -> None:
    mdp = _direct()
    assert mdp.state_index("y") == 1
    assert mdp.next_state.dtype == np.int64

"""Conceptually abstracted MDP without reward (CA-MDP\\R), paper section 5.3.

An MDP\\R is the tuple ``(S, A, T, gamma)``.  In the CA-MDP\\R of the paper the states are
symbolic (conceptually abstracted) descriptions of the scene, the actions are the base-level
actions (``reach``, ``move``, ``place`` ...) and the transitions come from what was *observed*
in demonstrations.  We keep the model deterministic:

    T(s, a, s') = 1  iff  s' = next_state[s, a]

with ``next_state[s, a] == -1`` meaning that taking ``a`` in ``s`` leaves the MDP, i.e. goes to
an absorbing terminal state whose value is 0.  Pairs never observed also go to ``-1``: we know
nothing of where they lead, and a value of 0 after them is the neutral assumption.

The reward is not part of the model; it is linear in the features (paper eq. 2),

    r_w(s, a) = w . phi(s, a),      phi = features[s, a, :]  (K features),

so a weight vector learned on one CA-MDP\\R applies to any other built with the same
``feature_names``.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, TypeVar

import numpy as np

__all__ = ["CAMDP", "Step", "TransitionConflictWarning"]

#: One demonstrated step: ``(state, action, next_state)``; ``next_state`` is ``None`` when the
#: demonstration ends (or leaves the modelled world) after the action.
Step = tuple[Hashable, str, Hashable | None]
State = TypeVar("State", bound=Hashable)

#: Index of the absorbing "left the MDP" state in ``CAMDP.next_state``.
EXIT = -1


class TransitionConflictWarning(UserWarning):
    """Two observations of the same (state, action) led to different next states."""


@dataclass(frozen=True, eq=False)
class CAMDP:
    """A deterministic CA-MDP\\R with linear reward features.

    Attributes:
        states: the symbolic states (any hashables), index ``i`` <-> ``states[i]``.
        actions: the base-level action names, index ``j`` <-> ``actions[j]``.
        next_state: ``(S, A)`` int array, the successor index or ``-1`` (absorbing, value 0).
        features: ``(S, A, K)`` float array, ``phi(s, a)``.
        feature_names: the ``K`` feature names (the reward is defined over these).
        gamma: discount factor in ``[0, 1)``.
        n_conflicts: number of observed transitions that disagreed with an earlier observation
            of the same (s, a) and were therefore ignored (see :meth:`from_trajectories`).

    The arrays are made read-only so that the frozen dataclass really is immutable; equality is
    identity (comparing arrays element-wise is not what ``==`` should silently do).
    """

    states: tuple[Hashable, ...]
    actions: tuple[str, ...]
    next_state: np.ndarray
    features: np.ndarray
    feature_names: tuple[str, ...]
    gamma: float
    n_conflicts: int = 0
    _state_index: dict[Hashable, int] = field(init=False, repr=False)
    _action_index: dict[str, int] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        states = tuple(self.states)
        actions = tuple(self.actions)
        names = tuple(self.feature_names)
        next_state = np.array(self.next_state, dtype=np.int64, copy=True)
        features = np.array(self.features, dtype=np.float64, copy=True)
        n_s, n_a, n_k = len(states), len(actions), len(names)

        if n_s == 0 or n_a == 0:
            raise ValueError("a CA-MDP needs at least one state and one action")
        state_index = {s: i for i, s in enumerate(states)}
        if len(state_index) != n_s:
            raise ValueError("states must be unique")
        action_index = {a: j for j, a in enumerate(actions)}
        if len(action_index) != n_a:
            raise ValueError("actions must be unique")
        if len(set(names)) != n_k:
            raise ValueError("feature_names must be unique")
        if next_state.shape != (n_s, n_a):
            raise ValueError(f"next_state has shape {next_state.shape}, expected {(n_s, n_a)}")
        if np.any((next_state < EXIT) | (next_state >= n_s)):
            raise ValueError(f"next_state entries must be in [-1, {n_s - 1}]")
        if features.shape != (n_s, n_a, n_k):
            raise ValueError(
                f"features has shape {features.shape}, expected {(n_s, n_a, n_k)} "
                "(states, actions, feature_names)"
            )
        if not np.all(np.isfinite(features)):
            raise ValueError("features must be finite")
        gamma = float(self.gamma)
        if not 0.0 <= gamma < 1.0:
            raise ValueError(f"gamma must be in [0, 1), got {gamma}")

        next_state.setflags(write=False)
        features.setflags(write=False)
        # frozen dataclass: normalised values are written through object.__setattr__
        for name, value in (
            ("states", states),
            ("actions", actions),
            ("feature_names", names),
            ("next_state", next_state),
            ("features", features),
            ("gamma", gamma),
            ("n_conflicts", int(self.n_conflicts)),
            ("_state_index", state_index),
            ("_action_index", action_index),
        ):
            object.__setattr__(self, name, value)

    # ------------------------------------------------------------------ sizes
    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_actions(self) -> int:
        return len(self.actions)

    @property
    def n_features(self) -> int:
        return len(self.feature_names)

    def restricted(self, features: np.ndarray) -> CAMDP:
        """The same CA-MDP with only the reward features ``features`` (indices, in order)."""
        keep = np.asarray(features, dtype=np.int64)
        return replace(
            self,
            features=self.features[:, :, keep],
            feature_names=tuple(self.feature_names[i] for i in keep),
        )

    @cached_property
    def levels(self) -> tuple[np.ndarray, ...] | None:
        """The states grouped by height (the longest path to leaving the MDP): every
        successor of a state lies in an earlier group. ``None`` when the transition graph has
        a cycle. Demonstrations rarely revisit a symbolic state, and on an acyclic CA-MDP
        one backward pass over these groups gives the exact soft values."""
        n_s = self.n_states
        successors = [sorted({int(t) for t in row if t >= 0}) for row in self.next_state]
        predecessors: list[list[int]] = [[] for _ in range(n_s)]
        for s, succ in enumerate(successors):
            for t in succ:
                predecessors[t].append(s)
        pending = [len(succ) for succ in successors]
        height = np.zeros(n_s, dtype=np.int64)
        ready = [s for s in range(n_s) if pending[s] == 0]
        done = 0
        while ready:
            s = ready.pop()
            done += 1
            for p in predecessors[s]:
                height[p] = max(height[p], height[s] + 1)
                pending[p] -= 1
                if pending[p] == 0:
                    ready.append(p)
        if done < n_s:
            return None
        order = np.argsort(height, kind="stable")
        bounds = np.flatnonzero(np.diff(height[order])) + 1
        return tuple(np.split(order, bounds))

    # ---------------------------------------------------------------- lookups
    def state_index(self, state: Hashable) -> int:
        """Index of a symbolic state; ``KeyError`` if the MDP does not know it."""
        try:
            return self._state_index[state]
        except (KeyError, TypeError):
            raise KeyError(f"unknown state {state!r} (the CA-MDP has {self.n_states})") from None

    def action_index(self, action: str) -> int:
        """Index of an action name; ``KeyError`` if the MDP does not know it."""
        try:
            return self._action_index[action]
        except (KeyError, TypeError):
            raise KeyError(
                f"unknown action {action!r}; expected one of {', '.join(self.actions)}"
            ) from None

    def encode(self, trajectory: Iterable[Sequence[Any]]) -> list[tuple[int, int]]:
        """Map a trajectory's ``(state, action[, next_state])`` steps to ``(s, a)`` indices.

        Only the first two elements of each step are used, so both ``(s, a)`` pairs and
        ``(s, a, s')`` steps are accepted.  Raises ``KeyError`` naming the offending step.
        """
        encoded: list[tuple[int, int]] = []
        for t, step in enumerate(trajectory):
            state, action = step[0], step[1]
            try:
                encoded.append((self.state_index(state), self.action_index(action)))
            except KeyError as err:
                raise KeyError(f"step {t}: {err.args[0]}") from None
        return encoded

    # ----------------------------------------------------------- construction
    @classmethod
    def from_trajectories(
        cls,
        trajectories: Iterable[Iterable[tuple[State, str, State | None]]],
        actions: Sequence[str],
        feature_fn: Callable[[State, str], np.ndarray],
        feature_names: Sequence[str],
        gamma: float = 0.9,
    ) -> CAMDP:
        """Build the deterministic CA-MDP\\R spanned by observed trajectories.

        Args:
            trajectories: each a sequence of ``(state, action, next_state_or_None)`` steps.
                ``None`` means "the demonstration ends here" and is recorded as ``-1``.
            actions: the full action set (actions never demonstrated still get a column).
            feature_fn: ``phi(state, action) -> (K,)``, called for *every* (s, a), including
                unobserved pairs (the caller knows what an action would activate).
            feature_names: the ``K`` names of the features.
            gamma: discount factor.

        States are numbered in order of first appearance (as a state or as a next state).
        The model is deterministic: if two observations of ``(s, a)`` disagree, the first is
        kept, the disagreement is counted in ``n_conflicts`` and a
        :class:`TransitionConflictWarning` is issued once for the whole build.
        """
        actions = tuple(actions)
        action_index = {a: j for j, a in enumerate(actions)}
        if len(action_index) != len(actions):
            raise ValueError("actions must be unique")

        state_index: dict[State, int] = {}

        def index_of(state: State) -> int:
            # setdefault keeps first-appearance order
            return state_index.setdefault(state, len(state_index))

        src: list[int] = []
        act: list[int] = []
        dst: list[int] = []
        for n, trajectory in enumerate(trajectories):
            for t, step in enumerate(trajectory):
                if len(step) != 3:
                    raise ValueError(
                        f"trajectory {n} step {t}: expected (state, action, next_state), "
                        f"got {step!r}"
                    )
                state, action, nxt = step
                if action not in action_index:
                    raise KeyError(
                        f"trajectory {n} step {t}: unknown action {action!r}; "
                        f"expected one of {', '.join(actions)}"
                    )
                src.append(index_of(state))
                act.append(action_index[action])
                dst.append(EXIT if nxt is None else index_of(nxt))

        states = tuple(state_index)
        n_s, n_a = len(states), len(actions)
        if n_s == 0:
            raise ValueError("no demonstrated steps: cannot build a CA-MDP")

        next_state = np.full((n_s, n_a), EXIT, dtype=np.int64)
        n_conflicts = 0
        if src:
            src_a, act_a, dst_a = (np.asarray(x, dtype=np.int64) for x in (src, act, dst))
            pair = src_a * n_a + act_a
            # np.unique returns the index of the first occurrence of every pair: that is the
            # observation we keep
            uniq, first = np.unique(pair, return_index=True)
            next_state.reshape(-1)[uniq] = dst_a[first]
            n_conflicts = int(np.count_nonzero(next_state.reshape(-1)[pair] != dst_a))
        if n_conflicts:
            warnings.warn(
                f"{n_conflicts} observed transition(s) disagree with an earlier observation of "
                "the same (state, action); the first observation was kept",
                TransitionConflictWarning,
                stacklevel=2,
            )

        names = tuple(feature_names)
        features = np.empty((n_s, n_a, len(names)), dtype=np.float64)
        # feature_fn is an arbitrary Python callable, so this loop cannot be vectorised
        for i, state in enumerate(states):
            for j, action in enumerate(actions):
                phi = np.asarray(feature_fn(state, action), dtype=np.float64)
                if phi.shape != (len(names),):
                    raise ValueError(
                        f"feature_fn({state!r}, {action!r}) returned shape {phi.shape}, "
                        f"expected ({len(names)},)"
                    )
                features[i, j] = phi

        return cls(
            states=states,
            actions=actions,
            next_state=next_state,
            features=features,
            feature_names=names,
            gamma=gamma,
            n_conflicts=n_conflicts,
        )

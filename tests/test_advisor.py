"""The Advisor with real engines: HermiT-reasoned O-PrO and pracmln learning and inference."""

from collections import Counter
from functools import partial

import numpy as np
import pytest

from irl.advice import intent_advice
from service.advisor.in_process import InProcessAdvisor
from service.advisor.mln import evidence
from service.advisor.mln.evidence import object_properties
from service.advisor.mln.from_demonstrations import learn
from service.advisor.mln.inference import MLNEngine
from service.advisor.ontology import UnknownObjectType
from service.advisor.reasoner import Reasoner, offered_only, unoffered_labels
from service.episodes import FeatureSpace, build_episodes
from service.scae.engine import SCAE
from service.scae.summary import RelationTracks, summarise
from service.worlds import load_world

pytestmark = pytest.mark.java  # HermiT reasons the ontology


@pytest.fixture(scope="module")
def split(sample):
    # Every other labelled video of both people (-s prints the accuracies). Learned from
    # Subject 1 and tested on Subject 3, the states' actions beat the majority class too, the
    # object-1 affordances do not: docs/history/evaluation-variants.md has the figures
    labelled = [d for d in sample if d.relations and d.segments]
    return labelled[0::2], labelled[1::2]


@pytest.fixture(scope="module")
def advisor(split, ontology, tmp_path_factory):
    """MLNs learned by pracmln from half of the real sample's labelled videos."""
    out = tmp_path_factory.mktemp("mln")
    learn(split[0], partial(object_properties, ontology), out_dir=out)
    return Reasoner(
        ontology,
        MLNEngine.from_file(out / "action.learned.mln"),
        MLNEngine.from_file(out / "affordance.learned.mln"),
    )


def _overlapping(demo, start, end):
    """The labelled segment overlapping frames [start, end] most (None if none does)."""
    seg = max(demo.segments, key=lambda s: min(end, s.end) - max(start, s.start))
    return seg if min(end, seg.end) >= max(start, seg.start) else None


def test_inferred_actions_and_affordances_beat_the_majority_class(advisor, split):
    """Held-out accuracy on the segments recognition uses: SCAE's symbolic states, each
    scored against the labelled segment it overlaps most."""
    train, test = split
    train_actions = Counter(s.action for d in train for s in d.segments)
    train_affordances = Counter(s.affordances["o1"] for d in train for s in d.segments)
    truth, guesses = [], []
    scae = SCAE(advisor)
    for demo in test:
        for step in scae.trajectory(demo.without_labels(), "qualitative").steps:
            seg = _overlapping(demo, step.start, step.end)
            if seg is None:
                continue
            truth.append((seg.action, seg.affordances["o1"]))
            guesses.append((step.action, step.affordances["o1"]))
    n = len(truth)
    action_acc = sum(t[0] == g[0] for t, g in zip(truth, guesses, strict=True)) / n
    affordance_acc = sum(t[1] == g[1] for t, g in zip(truth, guesses, strict=True)) / n
    majority_action = sum(t[0] == train_actions.most_common(1)[0][0] for t in truth) / n
    majority_affordance = sum(t[1] == train_affordances.most_common(1)[0][0] for t in truth) / n
    print(
        f"action {action_acc:.3f} (majority {majority_action:.3f}), "
        f"o1 affordance {affordance_acc:.3f} (majority {majority_affordance:.3f}), n={n}"
    )
    assert action_acc >= majority_action + 0.2
    assert affordance_acc >= majority_affordance + 0.05


def test_action_advice_is_a_distribution_and_cached(advisor, sample):
    demo = next(d for d in sample if d.id == "1204142055")
    tracks = RelationTracks.from_relations(demo.relations, demo.object_ids)
    summary = summarise(tracks.window(20, 85))
    first = advisor.action_advice(demo.object_types, summary, None)
    again = advisor.action_advice(demo.object_types, summary, None)
    assert sum(first.action_marginals.values()) == pytest.approx(1.0, abs=1e-6)
    for marginals in first.affordance_marginals.values():
        assert sum(marginals.values()) == pytest.approx(1.0, abs=1e-6)
    assert again.cached and again.action_marginals == first.action_marginals
    # A cached advice is a copy: changing it changes nothing cached.
    again.action_marginals.clear()
    next(iter(again.affordance_marginals.values())).clear()
    third = advisor.action_advice(demo.object_types, summary, None)
    assert third.action_marginals == first.action_marginals
    assert third.affordance_marginals == first.affordance_marginals
    advisor.cache_clear()
    assert not advisor.action_advice(demo.object_types, summary, None).cached


def test_affordances_are_only_those_the_object_type_offers(advisor, sample):
    demo = next(d for d in sample if d.intent == "cleaning_objects" and d.relations)
    tracks = RelationTracks.from_relations(demo.relations, demo.object_ids)
    for start in range(1, len(demo.relations) - 40, 40):
        advice = advisor.action_advice(
            demo.object_types, summarise(tracks.window(start, start + 40))
        )
        for obj, marginals in advice.affordance_marginals.items():
            offered = advisor.object_knowledge(demo.object_types[obj]).affordances
            assert sum(p for f, p in marginals.items() if f not in offered) == 0.0
            assert sum(marginals.values()) == pytest.approx(1.0, abs=1e-6)


def test_the_learned_networks_answer_as_pracmln_enumerates(advisor, split):
    """The engines' compiled exact inference against pracmln's EnumerationAsk, on the
    queries a held-out video's states make (actions, then affordances given each action)."""
    demo = max(split[1], key=lambda d: len(d.relations))
    plain = {
        name: MLNEngine(engine.text, compiled=False, cache_size=0)
        for name, engine in (
            ("action", advisor.action_engine),
            ("affordance", advisor.affordance_engine),
        )
    }
    objects, summaries = SCAE().states(demo, list(demo.relations))
    props = {o: advisor.properties(t) for o, t in objects.items()}
    queries, previous = [], None
    for summary in summaries:
        queries.append(
            ("action", *evidence.action_evidence(summary.objects, props, previous, load_world()))
        )
        for obj, obj_summary in summary.objects.items():
            queries += [
                (
                    "affordance",
                    *evidence.affordance_evidence(obj_summary, props[obj], a, load_world()),
                )
                for a in ("reaching", "opening", "null")
            ]
        previous = "moving"
    engines = {"action": advisor.action_engine, "affordance": advisor.affordance_engine}
    for name, literals, domains in queries:
        got = engines[name].infer(literals, [name], domains).marginals
        assert got == pytest.approx(
            plain[name].infer(literals, [name], domains).marginals, abs=1e-12
        )
    assert len(queries) > 20


def test_offered_only_conditions_on_the_ontology():
    marginals = {"openable": 0.6, "movable": 0.3, "stationary": 0.1, "scrubber": 0.0}
    cloth = frozenset({"movable", "stationary", "scrubber", "reachable"})
    assert offered_only(marginals, cloth) == pytest.approx(
        {"openable": 0.0, "movable": 0.75, "stationary": 0.25, "scrubber": 0.0}
    )
    assert offered_only(marginals, frozenset()) == marginals  # nothing known: unchanged
    # Nothing offered kept any probability: uniform over what is offered.
    assert offered_only({"openable": 1.0, "movable": 0.0}, frozenset({"movable"})) == {
        "openable": 0.0,
        "movable": 1.0,
    }


def test_labels_the_ontology_rules_out_are_reported(sample, ontology):
    assert unoffered_labels(sample, ontology) == []  # the sample agrees with O-PrO
    demo = next(d for d in sample if d.intent == "cleaning_objects" and d.segments)
    segments = list(demo.segments)
    segments[0] = segments[0].model_copy(update={"affordances": {"o1": "movable"}})
    [problem] = unoffered_labels([demo.model_copy(update={"segments": segments})], ontology)
    assert problem.startswith(
        f"{demo.id} frames {segments[0].start}-{segments[0].end}: o1 "
        "(microwave) is labelled movable"
    )
    assert 'opro:affords "movable"' in problem


def test_qualitative_trajectory_is_inferred_without_labels(advisor, split):
    demo = split[1][0].without_labels()
    trajectory = SCAE(advisor).trajectory(demo)
    assert trajectory.level == "qualitative" and trajectory.steps
    assert all(s.source == "inference" and s.action_marginals for s in trajectory.steps)
    assert all(set(s.affordances) == set(demo.object_ids) for s in trajectory.steps)


def _with_a_bystander(demo, relation):
    """The demonstration with a remote nobody takes, at ``relation`` to everything."""
    others = ["head", "right_hand", "left_hand", *demo.object_ids]
    return demo.model_copy(
        update={
            "objects": [
                *demo.objects,
                demo.objects[0].model_copy(update={"id": "o9", "type": "remote"}),
            ],
            "relations": [
                r.model_copy(update={"pairs": r.pairs | {f"{e}|o9": relation for e in others}})
                for r in demo.relations
            ],
        }
    )


@pytest.mark.parametrize("relation", ["far", "near"])
def test_an_object_no_hand_takes_changes_nothing(advisor, split, relation):
    demo = split[1][0].without_labels()
    scae = SCAE(advisor)
    alone, watched = (
        scae.trajectory(d, "qualitative") for d in (demo, _with_a_bystander(demo, relation))
    )
    assert watched.untouched == ("o9",) and "o9" not in watched.objects
    assert watched.steps == alone.steps and watched.objects == alone.objects


def test_unknown_object_type_lists_the_known_ones(advisor):
    with pytest.raises(UnknownObjectType) as info:
        advisor.object_knowledge("teapot")
    assert "teapot" in str(info.value) and "microwave" in str(info.value)


def test_state_advice_has_boundaries_per_unit(advisor):
    for unit in ("m", "mm", "px"):
        advice = advisor.state_advice(unit)
        assert advice.vocabulary == ("touch", "near", "medium", "far")
        assert advice.boundaries.unit == unit
    with pytest.raises(ValueError, match="known"):
        advisor.state_advice("furlong")


def test_reward_advice_points_at_what_the_first_demonstration_did(sample):
    demo = next(d for d in sample if d.intent == "picking_objects")
    space = FeatureSpace()
    episodes = build_episodes([SCAE().trajectory(demo)], space)
    w0 = InProcessAdvisor().reward_advice(episodes.mdp, episodes.demos[0])  # nothing loaded
    named = dict(zip(space.names, w0, strict=True))
    assert named["key:movable"] > 0 and named["key:reachable"] > 0
    assert named["key:pourto"] < 0  # never sought
    assert np.abs(w0).max() == pytest.approx(1.0)


def test_intent_advice_gives_reciprocal_saaty_matrices():
    weights = {"a": np.array([1.0, 0.0]), "b": np.array([0.0, 1.0]), "c": np.array([0.5, 0.5])}
    advice = intent_advice(weights, ["f1", "f2"])
    for matrix in advice.pairwise.values():
        np.testing.assert_allclose(matrix * matrix.T, 1.0)
        assert matrix.max() <= 9.0
    assert advice.priorities[0, 0] > advice.priorities[2, 0] > advice.priorities[1, 0]

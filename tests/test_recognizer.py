from dataclasses import replace

import numpy as np
import pytest

from service.advisor.in_process import InProcessAdvisor
from service.baselines import CosineNearestNeighbour, label_bag
from service.domain import ObjectSummary, SegmentSummary
from service.episodes import CONTACT_EVENTS, FeatureSpace
from service.recognizer import IntentRecognizer
from service.scae.engine import SCAE
from service.worlds import load_world

IDLE = load_world("cad120").idle_affordance


@pytest.fixture(scope="module")
def labelled(sample):
    demos = [d for d in sample if d.segments]
    return [SCAE().trajectory(d) for d in demos], [d.intent for d in demos]


@pytest.mark.parametrize("method", ["likelihood", "ahp"])
def test_recognises_a_person_it_never_saw_at_the_symbolic_level(sample, ontology, method):
    """Learned from one subject's labels, tested on the other's, both ways round, beside the
    plain baseline on the same split: the likelihood at least matches it (not every video can
    be right on these labels: Subject 1's unstacking and Subject 3's stacking of bowls have the
    same label sequences, each the other's training example), AHP stays at 41 or more, its floor
    since the symbolic features became roles and transitions (figures: docs/evaluation.md)."""
    scae = SCAE(InProcessAdvisor.load(ontology=ontology))
    labelled = [(scae.trajectory(d), d, d.subject) for d in sample if d.segments]
    correct = baseline = 0
    for test in ("Subject1", "Subject3"):
        train = [(t, d.intent) for t, d, s in labelled if s != test]
        model = IntentRecognizer(method=method, calibrate=False).fit(*zip(*train, strict=True))
        # read by what is done, by role: no object type, no scene
        assert not model.space_.classes and model.scene_ is None
        nearest = CosineNearestNeighbour().fit(
            [label_bag(d) for _, d, s in labelled if s != test], [i for _, i in train]
        )
        tested = [(t, d) for t, d, s in labelled if s == test]
        correct += sum(model.rank(t).ranking.best == (d.intent,) for t, d in tested)
        baseline += sum(nearest.predict(label_bag(d)) == d.intent for _, d in tested)
    assert correct >= (baseline if method == "likelihood" else 41)


def test_the_symbolic_answer_does_not_change_with_an_object_of_the_same_use(sample):
    """A person is free to pick up a box: swapping the object of a single-object video for
    another type that offers the same affordances (a book, a plate, a remote; a box, a
    medicine box) changes no symbolic answer. (With several objects, which is the key
    object is still learned by type.)"""
    same_use = {
        "book": "plate",
        "plate": "remote",
        "remote": "book",
        "box": "medcinebox",
        "medcinebox": "box",
    }
    scae = SCAE(InProcessAdvisor.load())
    labelled = [(d, d.intent) for d in sample if d.segments]
    model = IntentRecognizer(calibrate=False).fit(
        [scae.trajectory(d) for d, _ in labelled], [i for _, i in labelled]
    )
    swapped = 0
    for demo, _ in labelled:
        if len(demo.objects) > 1:
            continue
        objects = [
            o.model_copy(update={"type": same_use.get(o.type, o.type)}) for o in demo.objects
        ]
        if objects == list(demo.objects):
            continue
        swapped += 1
        other = demo.model_copy(update={"objects": objects})
        as_recorded = model.rank(scae.trajectory(demo)).ranking
        assert model.rank(scae.trajectory(other)).ranking.scores == pytest.approx(
            as_recorded.scores
        )
    assert swapped >= 8


def test_result_explains_itself(labelled):
    trajectories, intents = labelled
    model = IntentRecognizer().fit(trajectories, intents)
    result = model.rank(trajectories[0], explain=True)
    assert result.ranking.ranked[0][0] == result.intent
    assert abs(sum(result.ranking.scores.values()) - 1) < 1e-9  # a posterior
    assert set(result.reward_weights) == set(model.feature_names_)
    # the explanation costs a fit of its own and changes nothing of the answer
    plain = model.rank(trajectories[0])
    assert plain.reward_weights is None and plain.ranking == result.ranking
    assert plain.confidence == result.confidence and plain.undecided == result.undecided
    assert result.ranking.drivers and all(
        f in model.feature_names_ for f, _ in result.ranking.drivers
    )


def test_identical_intents_are_reported_as_a_tie(labelled):
    trajectories, intents = labelled
    picks = [t for t, i in zip(trajectories, intents, strict=True) if i == "picking_objects"]
    model = IntentRecognizer().fit(picks + picks, ["a"] * len(picks) + ["b"] * len(picks))
    ranking = model.rank(picks[0]).ranking
    assert set(ranking.best) == {"a", "b"}
    assert ("a", "b") in ranking.ties


def test_fit_is_deterministic_and_round_trips(labelled):
    trajectories, intents = labelled
    a = IntentRecognizer().fit(trajectories, intents)
    b = IntentRecognizer().fit(trajectories, intents)
    for intent in a.weights_:
        np.testing.assert_array_equal(a.weights_[intent], b.weights_[intent])
    restored = IntentRecognizer.from_dict(a.to_dict())
    assert restored.rank(trajectories[3]).ranking == a.rank(trajectories[3]).ranking
    # labels carry no relations: a model fitted on them has no contact events
    assert a.space_ == FeatureSpace(events=(), by_class=False, transitions=True)
    assert restored.space_ == a.space_
    observed = SegmentSummary(
        0,
        9,
        {
            "o1": ObjectSummary(
                "touch", "near", "touch", "far", True, False, True, False, True, True, False
            )
        },
    )
    with_relations = [
        replace(t, steps=tuple(replace(s, summary=observed) for s in t.steps))
        for t in trajectories[:6]
    ]
    with_events = IntentRecognizer().fit(with_relations, intents[:6])
    assert with_events.space_.events == CONTACT_EVENTS
    assert IntentRecognizer.from_dict(with_events.to_dict()).space_ == with_events.space_
    # a model stored before contact events could be features still loads, without them
    stored = a.to_dict()
    del stored["params"]["features"]["events"]
    assert IntentRecognizer.from_dict(stored).space_ == a.space_


def _reversed_objects(trajectory):
    return replace(trajectory, objects=dict(reversed(trajectory.objects.items())))


@pytest.mark.parametrize("method", ["likelihood", "ahp"])
def test_the_order_a_demonstration_lists_its_objects_in_does_not_matter(labelled, method):
    trajectories, intents = labelled
    model = IntentRecognizer(method=method).fit(trajectories, intents)
    # the sample lists the microwave first (before the food, the cloth ...)
    assert model.key_objects_.strengths["microwave"] > 0
    # (objects of one type, as the plates of a stack, are each as much the key object)
    several = [t for t in trajectories if len(set(t.objects.values())) > 1]
    assert len(several) >= 10
    for trajectory in several:
        given, listed_otherwise = model.rank(trajectory), model.rank(_reversed_objects(trajectory))
        assert listed_otherwise.ranking.scores == pytest.approx(given.ranking.scores)
        assert listed_otherwise.key_object == given.key_object == next(iter(trajectory.objects))
    # the key objects are what a stored model keeps; one stored before them has none, and
    # takes the object acted on first, whatever the order it is listed in
    restored = IntentRecognizer.from_dict(model.to_dict())
    assert restored.key_objects_ == model.key_objects_
    stored = model.to_dict()
    del stored["key_objects"]
    old = IntentRecognizer.from_dict(stored)
    microwave = next(t for t in several if "microwave" in t.objects.values())
    assert old.rank(_reversed_objects(microwave)).key_object == old.rank(microwave).key_object


def test_training_demonstrations_listed_in_another_order_teach_the_same(labelled):
    trajectories, intents = labelled
    model = IntentRecognizer().fit(trajectories, intents)
    # one demonstration of each intent with several objects lists them the other way round
    otherwise, first_of = [], set()
    for trajectory, intent in zip(trajectories, intents, strict=True):
        reverse = len(set(trajectory.objects.values())) > 1 and intent not in first_of
        first_of |= {intent} if reverse else set()
        otherwise.append(_reversed_objects(trajectory) if reverse else trajectory)
    assert len(first_of) >= 5
    again = IntentRecognizer().fit(otherwise, intents)
    assert all(again.key_objects_.of(t, IDLE) == model.key_objects_.of(t, IDLE) for t in otherwise)
    for intent in model.weights_:
        np.testing.assert_allclose(again.weights_[intent], model.weights_[intent])


def test_bad_parameters_are_refused(labelled):
    trajectories, intents = labelled
    with pytest.raises(ValueError, match="unknown method"):
        IntentRecognizer(method="vote").fit(trajectories, intents)
    with pytest.raises(ValueError, match="one intent label per trajectory"):
        IntentRecognizer().fit(trajectories, intents[:-1])


def test_the_model_does_not_depend_on_the_order_of_its_demonstrations(sample):
    """The same demonstrations in another order (an upload's, a folder's) give the same
    model: the Reward advice starts from each intent's first one in a canonical order."""
    labelled = [d for d in sample if d.segments]
    trajectories = [SCAE().trajectory(d, "symbolic") for d in labelled]
    intents = [d.intent for d in labelled]
    forward = IntentRecognizer().fit(trajectories, intents)
    backward = IntentRecognizer().fit(trajectories[::-1], intents[::-1])
    assert forward.feature_names_ == backward.feature_names_
    for intent, weights in forward.weights_.items():
        np.testing.assert_array_equal(weights, backward.weights_[intent])


def test_a_fit_is_remembered_and_both_rankings_share_one_build(labelled, monkeypatch):
    from irl.mlirl import MLIRL
    from service import recognizer

    trajectories, intents = labelled
    first = IntentRecognizer(calibrate=False).fit(trajectories, intents)
    fits = []
    original = MLIRL.fit
    monkeypatch.setattr(
        MLIRL, "fit", lambda self, *a, **k: fits.append(1) or original(self, *a, **k)
    )
    again = IntentRecognizer(calibrate=False).fit(trajectories, intents)
    assert not fits  # the same intents from the same demonstrations: nothing solved again
    for intent in first.weights_:
        np.testing.assert_array_equal(first.weights_[intent], again.weights_[intent])
    recognizer._FITS.clear()
    solved = IntentRecognizer(calibrate=False).fit(trajectories, intents)
    assert len(fits) == len(solved.weights_)
    for intent in first.weights_:
        np.testing.assert_array_equal(first.weights_[intent], solved.weights_[intent])
    _, both = first._rankings(trajectories[0], ("likelihood", "ahp"))
    for method, ranking in both.items():
        assert ranking == first.rank(trajectories[0], method).ranking

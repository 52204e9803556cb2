"""Confidence: the temperature, its error, novelty, and what a model decides with them."""

import numpy as np
import pytest

from irl.hir.calibration import (
    calibrated,
    expected_calibration_error,
    fit_temperature,
    novelty_threshold,
)
from service.recognizer import IntentRecognizer
from service.scae.engine import SCAE


def test_the_fitted_temperature_recovers_the_one_that_made_the_labels():
    rng = np.random.default_rng(0)
    logs = [rng.normal(0, 4, size=5) for _ in range(3000)]
    labels = [int(rng.choice(5, p=calibrated(row, 2.5))) for row in logs]
    assert fit_temperature(logs, labels) == pytest.approx(2.5, rel=0.1)


def test_the_calibration_error_is_zero_when_confidence_is_the_share_right_and_not_otherwise():
    assert expected_calibration_error([0.75] * 4, [True, True, True, False]) == pytest.approx(0)
    assert expected_calibration_error([0.95] * 4, [True, False, True, False]) == pytest.approx(0.45)


def test_the_novelty_threshold_separates_known_from_novel_fits_and_needs_both():
    assert novelty_threshold([-0.1, -0.2, -0.3], [-2.0, -3.0]) == pytest.approx(-1.15)
    assert novelty_threshold([-0.1, -0.2], []) is None
    # fits that do not separate at all choose nothing
    assert novelty_threshold([-1.0, -1.0], [-1.0]) is None


@pytest.fixture(scope="module")
def labelled(sample):
    demos = [d for d in sample if d.segments]
    return (
        [SCAE().trajectory(d) for d in demos],
        [d.intent for d in demos],
        [d.subject for d in demos],
    )


def test_the_confidence_is_learned_from_the_training_people_only(labelled):
    """Calibrated on Subject 3 alone, the model's calibration counts Subject 3's
    demonstrations only and does not change when Subject 1 is tested on it."""
    trajectories, intents, subjects = labelled
    train = [i for i, s in enumerate(subjects) if s == "Subject3"]
    model = IntentRecognizer().fit(
        [trajectories[i] for i in train], [intents[i] for i in train], [subjects[i] for i in train]
    )
    calibration = model.calibration_
    assert calibration is not None and calibration.held_out == len(train)
    assert "one subject" in calibration.scheme
    for i, s in enumerate(subjects):
        if s == "Subject1":
            model.rank(trajectories[i])
    assert model.calibration_ == calibration


def test_two_subjects_are_held_out_in_turn(labelled):
    trajectories, intents, subjects = labelled
    model = IntentRecognizer().fit(trajectories, intents, subjects)
    assert model.calibration_ is not None
    assert model.calibration_.scheme == "leave one subject out (2 subjects)"
    restored = IntentRecognizer.from_dict(model.to_dict())
    assert restored.calibration_ == model.calibration_
    answer = restored.rank(trajectories[0])
    assert answer.confidence == model.rank(trajectories[0]).confidence
    assert answer.decided == (answer.undecided is None)


@pytest.mark.parametrize("method", ["likelihood", "ahp"])
def test_a_near_tie_is_not_decided_with_either_method(labelled, method):
    """Two intents learned from the same demonstrations: whatever the scores' last digits,
    the answer is not decided."""
    trajectories, intents, _ = labelled
    picks = [t for t, i in zip(trajectories, intents, strict=True) if i == "picking_objects"]
    others = [t for t, i in zip(trajectories, intents, strict=True) if i == "making_cereal"]
    model = IntentRecognizer(method=method).fit(
        picks + picks + others, ["a"] * len(picks) + ["b"] * len(picks) + ["c"] * len(others)
    )
    answer = model.rank(picks[0])
    assert not answer.decided and answer.undecided
    assert answer.confidence is None or answer.confidence < 0.9


def test_a_model_learned_from_too_few_demonstrations_decides_nothing(labelled):
    trajectories, intents, _ = labelled
    few = [0, 1, len(intents) - 1]
    model = IntentRecognizer().fit([trajectories[i] for i in few], [intents[i] for i in few])
    answer = model.rank(trajectories[0])
    assert model.calibration_ is None and answer.confidence is None
    assert not answer.decided and "no calibrated confidence" in (answer.undecided or "")

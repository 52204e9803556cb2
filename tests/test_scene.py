import numpy as np
import pytest

from irl.camdp import CAMDP
from irl.hir.ranking import rank_by_ahp
from irl.hir.scene import SceneModel


@pytest.fixture
def model():
    scenes = [{"Cup"}] * 5 + [{"Cup", "MedicineBox"}] * 5
    intents = ["having_meal"] * 5 + ["taking_medicine"] * 5
    return SceneModel.fit(("Cup", "MedicineBox"), scenes, intents)


def test_an_intent_is_as_likely_as_the_objects_it_handles(model):
    # Laplace's rule: a kind seen in all 5 of an intent's demonstrations has 6/7, in none 1/7
    np.testing.assert_allclose(model.chances["having_meal"], [6 / 7, 1 / 7])
    np.testing.assert_allclose(model.chances["taking_medicine"], [6 / 7, 6 / 7])
    with_box = model.log_likelihood({"Cup", "MedicineBox"})
    assert with_box["taking_medicine"] > with_box["having_meal"]
    cup_only = model.log_likelihood({"Cup"})
    assert cup_only["having_meal"] > cup_only["taking_medicine"]
    # a kind the model does not know is no evidence
    assert model.log_likelihood({"Cup", "Plate"}) == cup_only


def test_the_scene_round_trips_and_rejects_unlabelled_scenes(model):
    again = SceneModel.from_dict(model.to_dict())
    assert again.log_likelihood({"Cup"}) == model.log_likelihood({"Cup"})  # exactly
    with pytest.raises(ValueError, match="one intent label per scene"):
        SceneModel.fit(("Cup",), [{"Cup"}], [])


def test_the_scene_reorders_an_ahp_ranking_it_disagrees_with():
    # one decision: the action taken seeks what having a meal values a little more
    mdp = CAMDP(
        ("s",),
        ("a0", "a1"),
        np.array([[-1, -1]]),
        np.array([[[1.0, 0.0], [0.0, 1.0]]]),
        ("f0", "f1"),
        0.9,
    )
    weights = {"having_meal": np.array([1.0, 0.2]), "taking_medicine": np.array([0.6, 1.0])}
    plain = rank_by_ahp(mdp, [(0, 0)], weights, 1.0)
    assert plain.ranked[0][0] == "having_meal"
    # a scene twenty times likelier under taking medicine (AHP's 9:1 does not outweigh it)
    scene = {"having_meal": np.log(0.01), "taking_medicine": np.log(0.2)}
    weighed = rank_by_ahp(mdp, [(0, 0)], weights, 1.0, scene=scene)
    assert weighed.ranked[0][0] == "taking_medicine"
    # the plain priorities times the scene's likelihood under each intent, renormalised
    product = {i: plain.scores[i] * np.exp(scene[i]) for i in weights}
    assert weighed.scores == pytest.approx(
        {i: p / sum(product.values()) for i, p in product.items()}
    )
    assert weighed.details["scene_log_likelihood"] == scene

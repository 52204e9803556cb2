"""The metric path end to end on SYNTHETIC data: positions -> QDC -> states -> MLN."""

import pytest

from service.advisor.in_process import InProcessAdvisor
from service.data.loaders import load_cad120
from service.data.synth import generate
from service.scae.engine import SCAE

pytestmark = pytest.mark.java  # HermiT reasons the ontology


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    root = tmp_path_factory.mktemp("synthetic")
    generate(root, subjects=("Synth1",), videos_per_intent=1, seed=3, left_handed=("Synth1",))
    return load_cad120(root).demonstrations


def test_metric_frames_become_an_inferred_symbolic_trajectory(synthetic, ontology):
    scae = SCAE(InProcessAdvisor.load(ontology=ontology))
    demo = next(d for d in synthetic if d.intent == "microwaving_food")
    assert demo.units == "px" and demo.frames and not demo.relations
    relations = scae.relations(demo, "metric")
    assert {"left_hand|o1", "o1|o2"} <= set(relations[0].pairs)
    trajectory = scae.trajectory(demo.without_labels(), "metric")
    assert trajectory.level == "metric"
    assert 3 <= len(trajectory.steps) <= 4 * len(demo.segments)
    assert all(s.source == "inference" for s in trajectory.steps)
    # a left-handed demonstrator still reaches: the hand relations are hand-invariant
    assert any(s.summary.objects["o1"].hand_nearest == "touch" for s in trajectory.steps)

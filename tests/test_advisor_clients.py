"""The two Advisor clients: the in-process Advisor's fair lock on the MLN engine
(service/advisor/in_process.py), and the remote Advisor (service/advisor/remote.py), which
over a service's ``/advice`` endpoints gives the in-process answers, serves a service's reward
advice in its stead, and is a 503 when that service cannot be reached."""

from __future__ import annotations

import threading

import pytest
from api_support import DEMOS, SYMBOLIC
from fastapi.testclient import TestClient

from service.advisor.in_process import FairLock, InProcessAdvisor
from service.advisor.mln.inference import InferenceTimeout
from service.advisor.remote import RemoteAdvisor
from service.api import schemas
from service.api.backend import Backend
from service.demonstration import Demonstration
from service.models import train_model
from service.scae.summary import RelationTracks, summarise

pytestmark = pytest.mark.java  # HermiT reasons the ontology


def test_fair_lock_bounds_the_wait() -> None:
    lock = FairLock()
    held, release = threading.Event(), threading.Event()

    def holder() -> None:
        with lock.hold(1.0):
            held.set()
            release.wait(5)

    thread = threading.Thread(target=holder)
    thread.start()
    held.wait(5)
    with pytest.raises(InferenceTimeout, match="waiting for another"), lock.hold(0.05):
        pass
    release.set()
    thread.join()
    with lock.hold(0.05):
        pass


def test_remote_advisor_gives_the_in_process_answers(client: TestClient) -> None:
    """RemoteAdvisor over this app's own /advice endpoints = InProcessAdvisor."""
    backend: Backend = client.app.state.backend
    local = backend.advisor
    assert isinstance(local, InProcessAdvisor)
    remote = RemoteAdvisor("http://testserver", transport=client._transport)
    try:
        assert remote.status()["ready"]
        assert remote.object_types() == local.object_types()
        assert remote.object_knowledge("bowl") == local.object_knowledge("bowl")
        assert {u: a.boundaries for u, a in remote.state_units().items()} == {
            u: a.boundaries for u, a in local.state_units().items()
        }
        demo = Demonstration.model_validate(DEMOS[SYMBOLIC])
        tracks = RelationTracks.from_relations(demo.relations, demo.object_ids)
        summary = summarise(tracks.window(40, 90))
        a, b = (c.action_advice(demo.object_types, summary, "reaching") for c in (local, remote))
        assert a.action_marginals == b.action_marginals
        assert a.affordance_marginals == b.affordance_marginals
        model = train_model([demo], None, model_id="m", levels=["symbolic"])
        rec = model.recognizers["symbolic"]
        from service.episodes import build_episodes

        trajectory = backend.scae.trajectory(demo, "symbolic")
        episodes = build_episodes([trajectory], rec.space_, rec.gamma)
        walk = episodes.demos[0]
        assert (
            local.reward_advice(episodes.mdp, walk) == remote.reward_advice(episodes.mdp, walk)
        ).all()
        remote_intent = remote.intent_advice(rec.weights_, rec.feature_names_)
        assert remote_intent == local.intent_advice(rec.weights_, rec.feature_names_)
        with pytest.raises(KeyError, match="known types"):
            remote.object_knowledge("spoon")
    finally:
        remote.close()


def test_reward_advice_for_an_episode_through_a_remote_advisor(client: TestClient) -> None:
    """The learner's form of the reward advice (an episode) on a service whose Advisor is
    another service's: the same weights as in-process."""
    local: Backend = client.app.state.backend
    remote = RemoteAdvisor("http://testserver", transport=client._transport)
    try:
        chained = Backend(local.settings, remote)
        request = schemas.RewardAdviceRequest.model_validate(
            {
                "episode": {
                    "feature_names": ["a", "b", "c"],
                    "steps": [
                        {"action": 0, "features": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]},
                        {"action": 1, "features": [[0.0, 0.0, 0.0], [1.0, 0.5, 0.0]]},
                    ],
                }
            }
        )
        assert chained.advice.reward_advice(request) == local.advice.reward_advice(request)
    finally:
        remote.close()


def test_remote_advisor_down_is_503() -> None:
    remote = RemoteAdvisor("http://127.0.0.1:9", timeout=2)
    with pytest.raises(Exception) as info:
        remote.object_types()
    assert info.value.status == 503 and "cannot reach" in info.value.detail
    assert remote.status()["ready"] is False

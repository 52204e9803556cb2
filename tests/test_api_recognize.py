"""``/health``, ``/ready`` and ``/recognize`` in process: the options, wrapped, bare or in the
query string; the demonstration's intent label never read; the objects' order not mattering;
the segments' boundary glitch repaired with a warning and a real overlap refused."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import httpx
import pytest
from api_support import DEMOS, SYMBOLIC, problem, stable
from fastapi.testclient import TestClient

from service.cli import build_parser

pytestmark = pytest.mark.java  # HermiT reasons the ontology


def test_health_and_ready(client: TestClient) -> None:
    assert client.get("/health").json()["status"] == "ok"
    checks = client.get("/ready").json()["checks"]
    assert checks["advisor"]["ready"] and checks["advisor"]["ontology"]["reasoned"]
    assert checks["default_model"] == {
        **checks["default_model"],
        "state": "ready",
        "present": True,
        "levels": ["symbolic"],
    }
    # it was trained on this start: what training was doing is not told once it is done
    assert "progress" not in checks["default_model"]


def test_recognize_wrapped_bare_and_query_options(client: TestClient) -> None:
    demo = DEMOS[SYMBOLIC]
    wrapped = client.post("/recognize", json={"demonstration": demo, "method": "likelihood"})
    assert wrapped.status_code == 200, wrapped.text
    body = wrapped.json()
    assert body["intent"] == "taking_food" and body["best"] == ["taking_food"]
    assert body["method"] == "likelihood" and body["level"] == body["model_level"] == "symbolic"
    assert [r["rank"] for r in body["ranking"]] == sorted(r["rank"] for r in body["ranking"])
    assert {s["source"] for s in body["trajectory"]["steps"]} == {"label"}
    assert body["reward_weights"] is None  # not asked to explain
    assert body["drivers"] and body["timing"]["total_ms"] > 0
    assert body["labelled_intent"] == "taking_food"
    # A bare demonstration with the options in the query string gives the same answer, and
    # a body without a content type is read as JSON.
    bare = client.post("/recognize?method=likelihood", content=json.dumps(demo))
    assert "content-type" not in bare.request.headers
    assert stable(bare.json()) == stable(body)
    # explain, in the body or the query: the same answer and the demonstration's own weights
    explained = client.post("/recognize?method=likelihood&explain=true", content=json.dumps(demo))
    weights = explained.json()["reward_weights"]
    assert weights and all(isinstance(w, float) for w in weights.values())
    assert stable({**explained.json(), "reward_weights": None}) == stable(body)


def test_the_intent_label_is_never_used(client: TestClient) -> None:
    demo = DEMOS[SYMBOLIC]
    relabelled = {**demo, "intent": "making_cereal"}
    unlabelled = {k: v for k, v in demo.items() if k != "intent"}
    answers = [
        stable(client.post("/recognize", json=d).json()) for d in (demo, relabelled, unlabelled)
    ]
    for a in answers:
        a.pop("labelled_intent")
    assert answers[0] == answers[1] == answers[2]


def test_the_order_of_the_objects_does_not_matter(client: TestClient) -> None:
    demo = DEMOS[SYMBOLIC]
    listed = client.post("/recognize", json=demo).json()
    food_first = client.post("/recognize", json={**demo, "objects": demo["objects"][::-1]}).json()
    microwave = next(o["id"] for o in demo["objects"] if o["type"] == "microwave")
    assert listed["key_object"] == food_first["key_object"] == microwave
    for answer in (listed, food_first):
        answer["trajectory"].pop("objects")
    assert stable(food_first) == stable(listed)


def _on_the_previous_end(demo: dict, index: int) -> dict:
    """``demo`` with segment ``index`` starting on the frame the segment before ends on (the
    CAD-120 labelling glitch; the sample's segments start a frame after)."""
    demo = copy.deepcopy(demo)
    demo["segments"][index]["start"] = demo["segments"][index - 1]["end"]
    return demo


def test_a_segment_on_the_previous_end_is_recognised_with_a_warning(
    client: TestClient, tmp_path: Path, monkeypatch, capsys
) -> None:
    demo = DEMOS[SYMBOLIC]
    end = demo["segments"][2]["end"]
    assert demo["segments"][3]["start"] == end + 1
    glitched = _on_the_previous_end(demo, 3)
    r = client.post("/recognize", json={"demonstration": glitched, "method": "likelihood"})
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["warnings"] == [
        f"segments[3].start: {end} moved to {end + 1}: the segment started on the frame "
        "segments[2] ends on (a CAD-120 labelling glitch); that frame stays with segments[2]"
    ]
    # Resolved, the segments are the sample's own: the same answer but for the warning.
    plain = client.post("/recognize", json={"demonstration": demo, "method": "likelihood"})
    assert plain.json()["warnings"] == []
    answer["warnings"] = []
    assert stable(answer) == stable(plain.json())
    assert answer["trajectory"]["steps"][3]["start"] == end + 1
    # The bare form says so too, and so does `affirl recognize`, on stderr.
    assert (
        client.post("/recognize", json=glitched)
        .json()["warnings"][0]
        .startswith("segments[3].start: ")
    )
    path = tmp_path / "glitch.json"
    path.write_text(json.dumps(glitched))
    monkeypatch.setattr(
        httpx,
        "post",
        lambda url, **kw: client.post(
            "/recognize", **{k: v for k, v in kw.items() if k in ("json", "params", "headers")}
        ),
    )
    args = build_parser().parse_args(["recognize", str(path), "--server", "http://x"])
    assert args.func(args) == 0
    assert f"warning: {path}: segments[3].start: {end} moved to" in capsys.readouterr().err


def test_a_real_overlap_of_segments_is_still_refused(client: TestClient) -> None:
    demo = _on_the_previous_end(DEMOS[SYMBOLIC], 3)
    demo["segments"][3]["start"] -= 1  # two frames shared: not the boundary glitch
    body = problem(client.post("/recognize", json=demo), 422)
    (error,) = body["errors"]
    assert error["field"] == "body.segments[3]"  # where the bare document has it
    assert "overlaps or precedes segments[2]" in error["reason"]

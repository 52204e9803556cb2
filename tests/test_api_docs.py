"""The API docs work on a network without internet access: every asset is the service's."""

import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from jsonschema import Draft202012Validator

from service.api.app import create_app
from service.api.settings import Settings
from service.worlds import load_world


@pytest.fixture
def client(tmp_path: Path) -> TestClient:
    # no lifespan (no `with`): the pages need neither the Advisor nor the store
    return TestClient(create_app(Settings(models=tmp_path)))


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_the_docs_pages_reference_no_other_host(client: TestClient, page: str) -> None:
    r = client.get(page)
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert not re.findall(r"https?://", r.text)  # no CDN, no fonts, no validator
    assets = re.findall(r'(?:src|href)="([^"]+)"', r.text)
    assert assets and all(a.startswith("/static/") for a in assets)
    for asset in assets:
        served = client.get(asset)
        assert served.status_code == 200 and served.content, asset
    assert "/openapi.json" in r.text
    assert client.get("/openapi.json").status_code == 200


def test_the_docs_are_not_operations_of_the_api(client: TestClient) -> None:
    paths = client.get("/openapi.json").json()["paths"]
    assert not any(p.startswith(("/docs", "/redoc", "/static")) for p in paths)


# The SVG namespace is a name the script gives createElementNS, never fetched.
_NOT_FETCHED = {"http://www.w3.org/2000/svg"}


def test_the_recognition_page_references_no_other_host(client: TestClient) -> None:
    r = client.get("/ui")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    # the browser itself refuses any other origin, whatever a dropped file contains
    policy = r.headers["content-security-policy"]
    assert "default-src 'none'" in policy and "connect-src 'self'" in policy
    links = re.findall(r'(?:src|href)="([^"]+)"', r.text)
    assets = [a for a in links if a.startswith("/static/")]
    assert {"/static/ui/app.js", "/static/ui/style.css"} <= set(assets)
    assert all(a.startswith("/") or a == "data:," for a in links), links
    texts = [r.text]
    for asset in assets:
        served = client.get(asset)
        assert served.status_code == 200 and served.content, asset
        texts.append(served.text)
    for text in texts:
        assert set(re.findall(r"https?://[^\s\"'`)]+", text)) <= _NOT_FETCHED
        assert "@import" not in text and "url(" not in text  # no stylesheet fetches either


def test_the_root_leads_to_the_page(client: TestClient) -> None:
    r = client.get("/", follow_redirects=False)
    assert r.status_code in (302, 307) and r.headers["location"] == "/ui"
    paths = client.get("/openapi.json").json()["paths"]
    assert not any(p in ("/", "/ui") or p.startswith("/static") for p in paths)


def _patterns_without_example(node: object, path: str, example: bool) -> list[str]:
    """Where a string pattern has no example of its own or on the property holding it (an
    ``anyOf`` of the pattern and null): those a documentation tool renders as the pattern."""
    if isinstance(node, list):
        return [
            found
            for i, item in enumerate(node)
            for found in _patterns_without_example(item, f"{path}/{i}", example)
        ]
    if not isinstance(node, dict):
        return []
    example = example or "examples" in node or "example" in node
    found = [path] if "pattern" in node and not example else []
    for key, value in node.items():
        if key == "propertyNames":  # a map's keys: shown as made-up names, not from the pattern
            continue
        # an example is of the schema it is on, so it covers only that schema's alternatives
        inherited = example and key in ("anyOf", "oneOf")
        found += _patterns_without_example(value, f"{path}/{key}", inherited)
    return found


def test_no_pattern_is_shown_as_an_example(client: TestClient) -> None:
    document = client.get("/openapi.json").json()
    assert _patterns_without_example(document, "", False) == []


def _component(document: dict, name: str) -> Draft202012Validator:
    """A validator of the document's component ``name``, its references resolved in it."""
    return Draft202012Validator(
        {"$ref": f"#/components/schemas/{name}", "components": document["components"]}
    )


def test_the_document_states_the_rules_across_fields(client: TestClient) -> None:
    """What the service refuses a client can know from the document: a demonstration with
    none of its three parts, advice on a segment given no way or two ways."""
    document = client.get("/openapi.json").json()
    demo = {"id": "d", "objects": [{"id": "o1", "type": "cup"}]}
    demonstration = _component(document, "Demonstration")
    assert not demonstration.is_valid(demo)
    assert not demonstration.is_valid({**demo, "segments": [], "relations": None})
    assert demonstration.is_valid({**demo, "relations": [{"frame": 1, "pairs": {}}]})
    advice = _component(document, "ActionAdviceRequest")
    relations = [{"frame": 1, "pairs": {}}]
    assert advice.is_valid({"objects": {"o1": "cup"}, "relations": relations, "frames": None})
    assert not advice.is_valid({"objects": {"o1": "cup"}})
    assert not advice.is_valid(
        {"objects": {"o1": "cup"}, "relations": relations, "frames": [{"frame": 1}]}
    )
    # the map form of objects: its keys are ids, not any string
    assert not advice.is_valid({"objects": {"o 1": "cup"}, "relations": relations})
    assert not advice.is_valid(
        {"objects": {"o1": "cup"}, "relations": relations, "previous_action": "juggling"}
    )
    before = {"frame": 0, "pairs": {}}
    assert advice.is_valid(
        {"objects": {"o1": "cup"}, "relations": relations, "previous_relations": before}
    )
    assert not advice.is_valid(
        {"objects": {"o1": "cup"}, "frames": [{"frame": 1}], "previous_relations": before}
    )
    reward = _component(document, "RewardAdviceRequest")
    episode = {"feature_names": ["f"], "steps": [{"action": 0, "features": [[0.0]]}]}
    with_relations = {**demo, "relations": relations}
    assert reward.is_valid({"episode": episode}) and reward.is_valid(
        {"demonstrations": [with_relations]}
    )
    assert not reward.is_valid({"episode": episode, "demonstrations": [with_relations]})
    assert not demonstration.is_valid({**with_relations, "objects": demo["objects"] * 2})
    segment = _component(document, "Segment")
    assert segment.is_valid({"start": 0, "end": 1, "action": "cleaning"})  # an alias, read
    assert not segment.is_valid({"start": 0, "end": 1, "action": "juggling"})
    assert not segment.is_valid(
        {"start": 0, "end": 1, "action": "moving", "affordances": {"o1": "edible"}}
    )


def test_the_document_states_the_servers_limits(tmp_path: Path) -> None:
    settings = Settings(models=tmp_path, max_objects=3, max_frames=50, max_stream_frames=70)
    document = TestClient(create_app(settings)).get("/openapi.json").json()
    demo = {"id": "d", "objects": [{"id": f"o{i}", "type": "cup"} for i in range(4)]}
    assert not _component(document, "Demonstration").is_valid(
        {**demo, "relations": [{"frame": 1, "pairs": {}}]}
    )
    frames = [{"frame": i, "pairs": {}} for i in range(51)]
    demo = {"id": "d", "objects": [{"id": "o1", "type": "cup"}]}
    assert not _component(document, "Demonstration").is_valid({**demo, "relations": frames})
    assert _component(document, "Demonstration").is_valid({**demo, "relations": frames[:50]})
    chunk = _component(document, "StreamChunk")
    assert chunk.is_valid({"relations": frames}) and not chunk.is_valid({"relations": frames * 2})
    opening = _component(document, "StreamOpenRequest")
    assert not opening.is_valid({"objects": {f"o{i}": "cup" for i in range(4)}})
    # answers are not bound by them
    answer = document["components"]["schemas"]["StreamOut"]["properties"]["objects"]
    assert "maxItems" not in answer


def test_every_status_an_operation_answers_is_documented(client: TestClient) -> None:
    # an unknown object type is a 404 wherever objects are taken
    for path in ("/advice/state", "/advice/action", "/recognize", "/streams"):
        responses = client.get("/openapi.json").json()["paths"][path]["post"]["responses"]
        assert "404" in responses, path


def test_the_document_states_the_vocabularies_and_the_rules_it_can(client: TestClient) -> None:
    """Object types as the served worlds' enum (tests/test_ontology.py checks each world's
    are HermiT's), ids
    that are not joints, frame numbers numpy can hold, a level a request names carried by
    its demonstration, a stream chunk of one kind; the rest said as x-affirl-rules."""
    document = client.get("/openapi.json").json()
    schemas = document["components"]["schemas"]
    assert schemas["DemoObject"]["properties"]["type"]["enum"] == list(
        dict.fromkeys(t for w in ("cad120", "breakfast") for t in load_world(w).object_types)
    )
    relations = [{"frame": 1, "pairs": {}}]
    demo = {"id": "d", "objects": [{"id": "o1", "type": "cup"}], "relations": relations}
    demonstration = _component(document, "Demonstration")
    assert demonstration.is_valid(demo)
    assert not demonstration.is_valid({**demo, "objects": [{"id": "o1", "type": "Toaster"}]})
    assert not demonstration.is_valid({**demo, "objects": [{"id": "head", "type": "cup"}]})
    assert not demonstration.is_valid({**demo, "relations": [{"frame": 2**31, "pairs": {}}]})
    advice = _component(document, "ActionAdviceRequest")
    assert not advice.is_valid({"objects": {"o1": "Toaster"}, "relations": relations})
    assert not advice.is_valid({"objects": {"left_hand": "cup"}, "relations": relations})
    recognize = _component(document, "RecognizeRequest")
    assert recognize.is_valid({"demonstration": demo, "level": "qualitative"})
    assert not recognize.is_valid({"demonstration": demo, "level": "symbolic"})
    reward = _component(document, "RewardAdviceRequest")
    assert not reward.is_valid({"demonstrations": [demo], "level": "metric"})
    chunk = _component(document, "StreamChunk")
    assert chunk.is_valid({"relations": relations}) and chunk.is_valid({"end": True})
    assert not chunk.is_valid({})
    assert not chunk.is_valid({"relations": relations, "frames": [{"frame": 1}]})
    segments = [{"start": 0, "end": 1, "action": "reaching"}]
    assert chunk.is_valid({"segments": segments})
    assert not chunk.is_valid({"segments": segments, "relations": relations})
    assert _component(document, "StreamOpenRequest").is_valid(
        {"objects": {"o1": "cup"}, "level": "symbolic"}
    )
    intent = _component(document, "IntentAdviceRequest")
    assert not intent.is_valid({"criteria": ["a", "a"], "weights": {"x": [1.0, 2.0]}})
    train = _component(document, "TrainRequest")
    assert not train.is_valid({"id": "m", "demonstrations": [demo]})
    assert train.is_valid({"id": "m", "demonstrations": [{**demo, "intent": "having_meal"}]})
    for name in ("Demonstration", "StreamChunk", "IntentAdviceRequest", "TrainRequest"):
        assert schemas[name]["x-affirl-rules"], name


def test_a_boolean_is_not_a_number(client: TestClient) -> None:
    # JSON Schema's number is not JSON's true; pydantic's lax float would read it as 1.0
    body = {"criteria": ["a"], "weights": {"x": [True]}}
    r = client.post("/advice/intent", json=body)
    assert r.status_code == 422 and "boolean" in r.text

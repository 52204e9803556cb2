"""The worked examples of docs/demonstration-v1.md are recognised as the document says: each
file of docs/examples/ gets the answer and the runner-up of its row, with their scores; the
metric file's positions give the qualitative file's relations; and the two variants the text
tells of (the cup listed at the symbolic level, the head left out) get the answers it gives,
with the confidences it gives."""

from __future__ import annotations

import copy
import json
import re
import time
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from service.api.app import create_app
from service.api.settings import Settings
from service.worlds import load_world

REPO = Path(__file__).resolve().parent.parent
DOC = REPO / "docs" / "demonstration-v1.md"
EXAMPLES = REPO / "docs" / "examples"
ROW = re.compile(
    r"^\| \[`(?P<file>bowl-into-microwave\.(?P<level>\w+)\.json)`\]\(examples/(?P=file)\) "
    r"\| (?P=level)[^|]* \| `(?P<intent>\w+)` \((?P<score>[\d.]+)\) "
    r"\| `(?P<second>\w+)` \((?P<second_score>[\d.]+)\) \|$",
    re.M,
)


def documented() -> list[dict[str, str]]:
    return [m.groupdict() for m in ROW.finditer(DOC.read_text())]


def example(level: str) -> dict:
    return json.loads((EXAMPLES / f"bowl-into-microwave.{level}.json").read_text())


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> TestClient:
    settings = Settings(
        models=Path(tmp_path_factory.mktemp("store")),
        default_levels=("symbolic", "qualitative"),
        rules_dir=load_world().rules_dir,
    )
    with TestClient(create_app(settings)) as c:
        deadline = time.monotonic() + 300  # the default model is trained on first start
        while c.get("/ready").status_code != 200:
            assert time.monotonic() < deadline, c.get("/ready").json()
            time.sleep(0.5)
        yield c


def recognise(client: TestClient, demo: dict) -> dict:
    r = client.post("/recognize", json=demo)
    assert r.status_code == 200, r.text
    return r.json()


def test_the_document_has_a_row_per_level() -> None:
    assert [row["level"] for row in documented()] == ["symbolic", "qualitative", "metric"]


@pytest.mark.java  # the default model's qualitative level needs the Advisor
@pytest.mark.parametrize("row", documented(), ids=lambda row: row["level"])
def test_each_example_gets_the_documented_answer(client: TestClient, row: dict) -> None:
    answer = recognise(client, example(row["level"]))
    assert answer["level"] == row["level"]
    first, second = answer["ranking"][:2]
    assert (first["intent"], second["intent"]) == (row["intent"], row["second"])
    # as the document rounds them, with room for another BLAS's last digits
    assert first["score"] == pytest.approx(float(row["score"]), abs=0.001)
    assert second["score"] == pytest.approx(float(row["second_score"]), abs=0.001)
    assert answer["intent"] == row["intent"]


@pytest.mark.java  # the default model's qualitative level needs the Advisor
def test_the_metric_positions_give_the_qualitative_relations(client: TestClient) -> None:
    metric, qualitative = example("metric"), example("qualitative")
    r = client.post(
        "/advice/state",
        json={"objects": metric["objects"], "frames": metric["frames"], "units": "m"},
    )
    assert r.status_code == 200, r.text
    objects = {o["id"] for o in metric["objects"]}
    computed = [
        {
            "frame": f["frame"],
            # the file leaves out what is far, and the pairs of two joints, which are not read
            "pairs": {
                pair: relation
                for pair, relation in f["pairs"].items()
                if relation != "far" and objects & set(pair.split("|"))
            },
        }
        for f in r.json()["relations"]
    ]
    assert computed == qualitative["relations"]


@pytest.mark.java  # the default model's qualitative level needs the Advisor
def test_the_variants_the_text_tells_of(client: TestClient) -> None:
    text = " ".join(DOC.read_text().split())  # as read, whatever the line breaks
    symbolic = example("symbolic")
    as_listed = recognise(client, symbolic)
    symbolic["objects"].append({"id": "o3", "type": "cup"})
    with_cup = recognise(client, symbolic)
    assert with_cup["ranking"] == as_listed["ranking"]  # the cup changes nothing
    assert f"({as_listed['confidence']:.2f} for the symbolic file, decided" in text
    assert as_listed["decided"]
    qualitative = recognise(client, example("qualitative"))
    assert f"{qualitative['confidence']:.2f} for the qualitative" in text
    assert not qualitative["decided"]
    headless = copy.deepcopy(example("qualitative"))
    for frame in headless["relations"]:
        frame["pairs"] = {k: v for k, v in frame["pairs"].items() if not k.startswith("head|")}
    first, second = recognise(client, headless)["ranking"][:2]
    assert first["intent"] == "microwaving_food"
    assert f"`microwaving_food`, by {first['score']:.3f} to {second['score']:.3f}" in text


def test_the_files_are_what_the_phase_table_writes(tmp_path: Path, monkeypatch) -> None:
    import importlib.util

    spec = importlib.util.spec_from_file_location("worked", REPO / "tools" / "worked_examples.py")
    assert spec is not None and spec.loader is not None
    worked = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(worked)
    monkeypatch.setattr(worked, "OUT", tmp_path)
    worked.main()
    for level in ("symbolic", "qualitative", "metric"):
        name = f"bowl-into-microwave.{level}.json"
        assert (tmp_path / name).read_text() == (EXAMPLES / name).read_text()

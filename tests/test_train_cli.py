"""``affirl train``: a model trained from a folder into the model store the service serves,
through the training path ``POST /models`` uses, so both make the same model."""

import json
import shutil
from pathlib import Path

import pytest

from service.cli import main
from service.data import SAMPLE_DEMOS, SAMPLE_ROOT
from service.data.loaders import detect_and_load, load_demonstrations
from service.evaluation import evaluate
from service.evaluation.options import EvaluationOptions
from service.models import data_fingerprint
from service.store import ModelStore
from service.worlds import load_world

# taking_food and cleaning_objects, by Subject1 and Subject3, with segments and relations
TWO_SUBJECTS = ["0510180218", "0510181236", "0510144057", "0510144324"]
ONE_SUBJECT = ["0510180218", "0510180342", "0510181236", "0510181310"]  # Subject1 only


def folder(tmp_path: Path, ids: list[str], name: str = "data") -> Path:
    out = tmp_path / name
    out.mkdir()
    for i in ids:
        shutil.copy(SAMPLE_DEMOS / f"{i}.json", out)
    return out


def train(tmp_path: Path, data: Path, *extra: str) -> int:
    return main(["train", str(data), "--models", str(tmp_path / "store"), "--quiet", *extra])


def test_help_explains_train(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["train", "--help"])
    assert exc.value.code == 0
    out = " ".join(capsys.readouterr().out.split())
    for said in ("--name", "--models", "--levels", "--replace", "--evaluate", "POST /models"):
        assert said in out


@pytest.mark.java  # the Advisor (HermiT) gives the objects' O-PrO classes
def test_train_stores_a_model_with_its_data_fingerprint_and_cross_validation(tmp_path, capsys):
    data = folder(tmp_path, TWO_SUBJECTS)
    assert train(tmp_path, data, "--name", "mine", "--levels", "symbolic", "--evaluate") == 0
    out = capsys.readouterr().out
    assert "stored model mine (symbolic" in out and "under loso" in out

    model = ModelStore(tmp_path / "store").get("mine")
    assert model is not None and sorted(model.recognizers) == ["symbolic"]
    assert model.intents == ["cleaning_objects", "taking_food"]
    demos = load_demonstrations(data).demonstrations
    assert model.training["data_sha256"] == data_fingerprint(demos)
    # the accuracy stored is the harness's own, under the protocol it used
    stored = model.training["evaluation"]["symbolic"]
    options = EvaluationOptions(protocol="loso", level="symbolic", method="ahp", progress=False)
    expected = evaluate(demos, options)
    assert stored["protocol"] == stored["requested"] == "loso"
    assert stored["accuracy"] == expected.accuracy and stored["n"] == 4
    assert [f["test"] for f in stored["folds"]] == ["Subject1", "Subject3"]

    # affirl recognize serves it from the same store
    demo = SAMPLE_DEMOS / "0510180342.json"
    store = str(tmp_path / "store")
    assert main(["recognize", str(demo), "--model", "mine", "--models", store, "--json"]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["model"] == "mine" and answer["method"] == "ahp"


@pytest.mark.java  # the Advisor (HermiT) gives the objects' O-PrO classes
def test_train_from_a_cad120_annotation_root(tmp_path, capsys):
    root = tmp_path / "cad120"
    shutil.copytree(SAMPLE_ROOT / "Subject1_annotations", root / "Subject1_annotations")
    assert train(tmp_path, root, "--name", "cad") == 0
    model = ModelStore(tmp_path / "store").get("cad")
    demos = detect_and_load(root).demonstrations
    assert model.training["data_sha256"] == data_fingerprint(demos)
    assert model.training["levels"]["symbolic"]["subjects"] == ["Subject1"]
    assert len(model.intents) == 9  # every labelled activity of the sample's Subject1


@pytest.mark.java  # the Advisor (HermiT) gives the objects' O-PrO classes
def test_a_single_subject_is_cross_validated_by_demonstration_and_says_so(tmp_path, capsys):
    data = folder(tmp_path, ONE_SUBJECT)
    assert train(tmp_path, data, "--name", "one", "--levels", "symbolic", "--evaluate") == 0
    out = capsys.readouterr().out
    assert "under lodo" in out and "loso requested, lodo used: DATA has a single subject" in out
    stored = ModelStore(tmp_path / "store").get("one").training["evaluation"]["symbolic"]
    assert (stored["requested"], stored["protocol"], stored["n"]) == ("loso", "lodo", 4)
    assert any("single subject" in note for note in stored["notes"])


@pytest.mark.java  # the Advisor (HermiT) gives the objects' O-PrO classes
def test_an_existing_name_needs_replace(tmp_path, capsys):
    first = folder(tmp_path, TWO_SUBJECTS[:2], "first")
    second = folder(tmp_path, TWO_SUBJECTS, "second")
    assert train(tmp_path, first, "--name", "m", "--levels", "symbolic") == 0
    capsys.readouterr()
    assert train(tmp_path, second, "--name", "m", "--levels", "symbolic") == 1
    err = capsys.readouterr().err
    assert "already exists" in err and "--replace" in err
    kept = ModelStore(tmp_path / "store").get("m")
    assert kept.training["demonstrations"] == 2  # untouched
    assert train(tmp_path, second, "--name", "m", "--levels", "symbolic", "--replace") == 0
    assert ModelStore(tmp_path / "store").get("m").training["demonstrations"] == 4


@pytest.mark.java
@pytest.mark.parametrize(
    ("name", "said"),
    [
        ("bad name", "is not a model id"),
        ("-leading-dash", "is not a model id"),
        ("x" * 65, "is not a model id"),
        ("default", "reserved"),
    ],
)
def test_a_bad_name_is_refused_and_nothing_is_stored(tmp_path, capsys, name, said):
    data = folder(tmp_path, TWO_SUBJECTS[:2])
    code = train(tmp_path, data, "--levels", "symbolic", f"--name={name}")
    assert code in (1, 2)
    assert said in capsys.readouterr().err
    store = tmp_path / "store"
    assert not store.exists() or ModelStore(store).ids() == []


@pytest.mark.java  # the Advisor (HermiT) gives the objects' O-PrO classes
def test_bad_data_and_levels_are_refused(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(SystemExit, match="no demonstration could be loaded"):
        train(tmp_path, empty, "--name", "m")
    with pytest.raises(SystemExit) as exc:
        main(["train", str(empty), "--name", "m", "--levels", "symbolic,abstract"])
    assert exc.value.code == 2
    assert "unknown levels abstract" in capsys.readouterr().err
    # demonstrations without metric frames train nothing at the metric level
    data = folder(tmp_path, TWO_SUBJECTS[:2])
    assert train(tmp_path, data, "--name", "m", "--levels", "metric") == 1
    assert "nothing to train at metric" in capsys.readouterr().err


def test_the_fingerprint_is_of_the_data_not_its_order():
    demos = load_demonstrations(SAMPLE_DEMOS).demonstrations[:5]
    assert data_fingerprint(demos) == data_fingerprint(list(reversed(demos)))
    assert data_fingerprint(demos) != data_fingerprint(demos[:4])


@pytest.mark.java  # HermiT, and pracmln learning in a process of its own
def test_train_learns_the_mlns_into_the_model_and_the_service_recognises_with_them(tmp_path):
    """--learn-mln: the MLN weights are learned from DATA's labelled segments, stored in the
    model, and the service infers a new demonstration's steps with them, not with its own."""
    from api_support import wait_ready
    from fastapi.testclient import TestClient

    from service.advisor.in_process import InProcessAdvisor
    from service.api.app import create_app
    from service.api.settings import Settings
    from service.demonstration import Demonstration
    from service.scae.engine import SCAE

    data = folder(tmp_path, TWO_SUBJECTS)
    args = ["--name", "mine", "--levels", "qualitative", "--learn-mln"]
    assert train(tmp_path, data, *args) == 0
    model = ModelStore(tmp_path / "store").get("mine")
    assert model is not None and model.networks is not None
    assert model.training["mln"]["learned_from"] == len(TWO_SUBJECTS)
    shipped = (load_world().rules_dir / "action.learned.mln").read_text()
    assert model.networks["action"] != shipped  # learned from these four, not the bundled 62
    rules = tmp_path / "rules"
    rules.mkdir()
    for name, text in model.networks.items():
        (rules / f"{name}.learned.mln").write_text(text)

    test = Demonstration.model_validate_json((SAMPLE_DEMOS / "0510180342.json").read_text())
    own = SCAE(InProcessAdvisor.load(rules_dir=rules)).trajectory(
        test.without_labels(), "qualitative"
    )
    settings = Settings(models=tmp_path / "store", default_levels=())
    with TestClient(create_app(settings)) as client:
        body = {"demonstration": test.model_dump(mode="json", by_alias=True, exclude_none=True)}
        wait_ready(client)
        answer = client.post("/recognize", json={**body, "model": "mine", "level": "qualitative"})
    assert answer.status_code == 200, answer.text
    steps = answer.json()["trajectory"]["steps"]
    assert [s["action"] for s in steps] == own.actions
    assert [s["action_marginals"] for s in steps] == [s.action_marginals for s in own.steps]
    # and not those of the service's own networks, which read the same states otherwise
    shipped_steps = (
        SCAE(InProcessAdvisor.load()).trajectory(test.without_labels(), "qualitative").steps
    )
    assert [s["action_marginals"] for s in steps] != [s.action_marginals for s in shipped_steps]

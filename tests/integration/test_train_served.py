"""``affirl train`` into a store that a real ``affirl serve --models DIR`` then serves (issue
18): listed by GET /models, recognised with ``"model": NAME``, and the same model as
``POST /models`` trains from the same demonstrations."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from live import REPO, Server, wait_job

from service.data import SAMPLE_DEMOS
from service.data.loaders import load_demonstrations
from service.models import data_fingerprint
from service.worlds import load_world

KEY = "integration-key"
# taking_food and cleaning_objects by Subject1 and Subject3, with segments and relations
TRAIN = ["0510180218", "0510181236", "0510144057", "0510144324"]
TEST = "0510180342"  # Subject1, taking_food


def test_a_model_trained_by_the_cli_is_served(tmp_path: Path) -> None:
    data = tmp_path / "data"
    data.mkdir()
    for i in TRAIN:
        shutil.copy(SAMPLE_DEMOS / f"{i}.json", data)
    store = tmp_path / "store"
    trained = subprocess.run(
        [
            sys.executable,
            "-m",
            "service.cli",
            "train",
            str(data),
            "--name",
            "from-cli",
            "--models",
            str(store),
            "--levels",
            "symbolic,qualitative",
        ],
        cwd=REPO,
        env={**os.environ, "AFFIRL_RULES_DIR": str(load_world().rules_dir)},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert trained.returncode == 0, trained.stderr
    assert "stored model from-cli (qualitative, symbolic" in trained.stdout
    assert "qualitative level: 100%" in trained.stderr and "4/4" in trained.stderr  # the bar

    with Server(store, tmp_path / "serve.log", key=KEY, levels="none") as server:
        server.wait_ready()
        http = server.http
        listed = {m["id"]: m for m in http.get("/models").json()["models"]}
        assert listed["from-cli"]["available"], listed
        assert listed["from-cli"]["levels"] == ["qualitative", "symbolic"]
        detail = http.get("/models/from-cli").json()
        sent = load_demonstrations(data).demonstrations
        assert detail["training"]["data_sha256"] == data_fingerprint(sent)

        demo = json.loads((SAMPLE_DEMOS / f"{TEST}.json").read_text())
        for level in ("symbolic", "qualitative"):
            r = http.post(
                "/recognize", json={"demonstration": demo, "model": "from-cli", "level": level}
            )
            assert r.status_code == 200, r.text
            answer = r.json()
            assert answer["model"] == "from-cli" and answer["level"] == level
            assert {i["intent"] for i in answer["ranking"]} == {"taking_food", "cleaning_objects"}

        # POST /models with the same demonstrations trains the same model: one training path
        # (in the order the CLI read the files: the fit depends on the training order)
        body = {
            "id": "from-http",
            "levels": ["symbolic", "qualitative"],
            "demonstrations": [
                d.model_dump(mode="json", by_alias=True, exclude_none=True) for d in sent
            ],
        }
        r = http.post("/models", json=body, headers={"X-API-Key": KEY})
        assert r.status_code == 202, r.text
        assert wait_job(http, r.json())["state"] == "succeeded"
        twin = http.get("/models/from-http").json()
        assert twin["training"]["data_sha256"] == detail["training"]["data_sha256"]
        assert twin["training"]["levels"] == detail["training"]["levels"]
        for level in ("symbolic", "qualitative"):
            assert twin["levels"][level]["weights"] == detail["levels"][level]["weights"]

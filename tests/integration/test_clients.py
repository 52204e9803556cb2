"""The generated clients against the live service.

One ``affirl serve`` per module (uvicorn subprocess on a free loopback port, a temporary model
store, a symbolic-only default model so it is ready in seconds). It serves the committed
OpenAPI document, and answers the same calls through the Python client (clients/python) and
the TypeScript client (clients/typescript, run with node); the code of both clients' READMEs
runs against it as shown.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import httpx
import pytest
from live import REPO, Server

from service.data import SAMPLE_DEMOS

CLIENTS = REPO / "clients"
TS = CLIENTS / "typescript"
DEMO = REPO / "service" / "data" / "cad120" / "demos" / "1204144410.json"
KEY = "clients-test-key"
REGENERATE = "run `make clients` (clients/generate.sh) and commit the result"


@pytest.fixture(scope="module")
def service(tmp_path_factory) -> str:
    """Base URL of a running service whose default model is there (``/ready`` answered 200)."""
    tmp = tmp_path_factory.mktemp("clients")
    server = Server(tmp / "models", tmp / "serve.log", key=KEY)
    try:
        server.wait_ready()
        yield server.url
    finally:
        server.stop()


def test_served_document_is_the_committed_one(service: str) -> None:
    committed = json.loads((CLIENTS / "openapi.json").read_text(encoding="utf-8"))
    served = httpx.get(f"{service}/openapi.json", timeout=30).raise_for_status().json()
    if served != committed:
        paths = sorted(set(served.get("paths", {})) ^ set(committed.get("paths", {})))
        schemas = sorted(
            set(served.get("components", {}).get("schemas", {}))
            ^ set(committed.get("components", {}).get("schemas", {}))
        )
        pytest.fail(
            "the served OpenAPI document differs from clients/openapi.json "
            f"(paths only in one: {paths}; schemas only in one: {schemas}): {REGENERATE}"
        )


def readme_code(readme: Path, language: str, comment: str) -> str:
    """The README's ``language`` blocks, in order, as one program; a ``comment`` line before
    each says where it comes from, so a traceback names the block."""
    text = readme.read_text(encoding="utf-8")
    blocks = [
        f"{comment} {readme.relative_to(REPO)}, line {text.count(chr(10), 0, m.start()) + 2}\n"
        f"{m[1]}"
        for m in re.finditer(rf"^```{language}\n(.*?)^```$", text, re.DOTALL | re.MULTILINE)
    ]
    assert blocks, f"{readme} has no {language} blocks"
    return "\n".join(blocks)


def readme_env(service: str) -> dict[str, str]:
    """The service's address and key; no AFFIRL_DEMO, so the READMEs' default path is read."""
    env = {k: v for k, v in os.environ.items() if k != "AFFIRL_DEMO"}
    return {**env, "AFFIRL_URL": service, "AFFIRL_API_KEY": KEY}


def readme_printed(out: str) -> None:
    """What both READMEs print: an answer, a trained model's answer, a 422 naming the field
    and the reason, a 404 listing the model it trained, a stream's answers to its end."""
    assert re.search(r"^intent: \w+ decided: (True|true|False|false)$", out, re.MULTILINE), out
    assert re.search(r"^my-model says: \w+$", out, re.MULTILINE), out
    assert "left out of the symbolic level: having_meal" in out, out
    assert re.search(r"^422 Invalid request$", out, re.MULTILINE), out
    assert re.search(r"^  body\.demonstration\.segments\[1\]: overlaps .+$", out, re.MULTILINE), out
    assert re.search(r"^404 .*no-such-model.* known: .*my-model", out, re.MULTILINE), out
    # the stream's answers, the last after all of the demonstration's frames
    followed = json.loads((SAMPLE_DEMOS / "0510182019.json").read_text(encoding="utf-8"))
    answers = re.findall(r"^after (\d+) frames: \w+ \((?:not yet )?decided\)$", out, re.M)
    assert answers and int(answers[-1]) == len(followed["relations"]), out


def test_committed_clients_cover_the_document() -> None:
    """Both generated clients were generated from the committed document (cheap checks)."""
    document = json.loads((CLIENTS / "openapi.json").read_text(encoding="utf-8"))
    operations = [(path, method) for path, ops in document["paths"].items() for method in ops]
    modules = [
        p
        for p in (CLIENTS / "python" / "affordance_irl_client" / "api").rglob("*.py")
        if p.name != "__init__.py"
    ]
    assert len(modules) == len(operations), f"clients/python is stale: {REGENERATE}"
    types = (TS / "src" / "schema.d.ts").read_text(encoding="utf-8")
    missing = [path for path in document["paths"] if f'"{path}": {{' not in types]
    assert not missing, f"clients/typescript/src/schema.d.ts lacks {missing}: {REGENERATE}"


def test_python_client(service: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(CLIENTS / "python"))
    from affordance_irl_client import AuthenticatedClient, Client
    from affordance_irl_client.api.advice import state_advice_advice_state_get
    from affordance_irl_client.api.health import health_health_get, ready_ready_get
    from affordance_irl_client.api.recognition import recognize_recognize_post
    from affordance_irl_client.models import (
        Health,
        ProblemDetails,
        Ready,
        RecognizeRequest,
        RecognizeResponse,
        StateAdviceResponse,
    )

    with Client(base_url=service, timeout=httpx.Timeout(120)) as open_client:
        health = health_health_get.sync(client=open_client)
        assert isinstance(health, Health) and health.version
        ready = ready_ready_get.sync(client=open_client)
        assert isinstance(ready, Ready) and ready.ready

    # The key is for writes; reads accept it too (and need it when AFFIRL_READ_KEY is set).
    with AuthenticatedClient(
        base_url=service,
        token=KEY,
        prefix="",
        auth_header_name="X-API-Key",
        timeout=httpx.Timeout(120),
    ) as client:
        state = state_advice_advice_state_get.sync(client=client)
        assert isinstance(state, StateAdviceResponse), state
        assert state.vocabulary and state.units.additional_properties

        document = json.loads(DEMO.read_text(encoding="utf-8"))
        body = RecognizeRequest.from_dict({"demonstration": document})
        response = recognize_recognize_post.sync_detailed(client=client, body=body)
        answer = response.parsed
        assert not isinstance(answer, ProblemDetails), answer
        assert isinstance(answer, RecognizeResponse), response.content[:500]
        assert answer.demonstration_id == document["id"]
        ranking = [(r.intent, r.rank, r.score) for r in answer.ranking]
        assert len(ranking) > 1, ranking
        assert ranking[0][1] == 1 and [r[1] for r in ranking] == sorted(r[1] for r in ranking)
        assert answer.intent == ranking[0][0] and answer.intent in answer.best
        assert answer.trajectory.steps, "the symbolic trajectory comes back"

        # Problems parse too: an unknown model is a 404 naming the known ones.
        missing = recognize_recognize_post.sync_detailed(
            client=client,
            body=RecognizeRequest.from_dict({"demonstration": document, "model": "no-such-model"}),
        )
        assert missing.status_code == 404, missing.content[:500]
        assert isinstance(missing.parsed, ProblemDetails) and missing.parsed.detail


def test_python_readme(service: str, tmp_path: Path) -> None:
    """clients/python/README.md's blocks run as shown, from the repository's root (where the
    sample path they default to is), with the service's address and key."""
    template = CLIENTS / "python-templates" / "README.md.jinja"
    readme = CLIENTS / "python" / "README.md"
    # The template uses no Jinja, so rendering it is a copy: the committed README is current.
    assert readme.read_text(encoding="utf-8") == template.read_text(encoding="utf-8"), REGENERATE
    script = tmp_path / "readme.py"
    script.write_text(readme_code(readme, "python", "#"), encoding="utf-8")
    # the client as committed, not as installed
    env = {**readme_env(service), "PYTHONPATH": str(CLIENTS / "python")}
    run = subprocess.run(
        [sys.executable, str(script)],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, f"the README's Python failed:\n{run.stdout}\n{run.stderr}"
    readme_printed(run.stdout)


@pytest.fixture(scope="module")
def node() -> str:
    """Node, once the TypeScript client is built into dist/ (what `npm run build` does)."""
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not on PATH (Node 20 runs the TypeScript client)")
    if not (TS / "node_modules").is_dir():
        pytest.skip(
            "clients/typescript/node_modules is missing: run `make install` "
            "(npm ci --prefix clients/typescript)"
        )
    build = subprocess.run(
        [node, "node_modules/typescript/bin/tsc", "-p", "."],
        cwd=TS,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert build.returncode == 0, f"tsc failed:\n{build.stdout}\n{build.stderr}"
    shutil.copy(TS / "src" / "schema.d.ts", TS / "dist" / "schema.d.ts")
    return node


def test_typescript_client(service: str, node: str) -> None:
    env = {**os.environ, "AFFIRL_URL": service, "AFFIRL_API_KEY": KEY, "AFFIRL_DEMO": str(DEMO)}
    run = subprocess.run(
        [node, "--test", "test/live.test.mjs"],
        cwd=TS,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    output = f"{run.stdout}\n{run.stderr}"
    assert run.returncode == 0, f"node --test failed:\n{output}"
    counts = dict(re.findall(r"^# (pass|fail|skipped) (\d+)$", run.stdout, re.MULTILINE))
    assert counts.get("fail") == "0" and counts.get("skipped") == "0", output
    assert int(counts.get("pass", 0)) >= 4, output


def test_typescript_readme(service: str, node: str) -> None:
    """clients/typescript/README.md's blocks type-check as one module with the package's
    compiler options against the built client (imported by its package name, as a user
    would), and run as shown from the repository's root."""
    folder = TS / "dist" / "readme"  # dist/: built, not committed; inside the package, so
    folder.mkdir(exist_ok=True)  # "affordance-irl-client" resolves to it
    (folder / "readme.mts").write_text(readme_code(TS / "README.md", "ts", "//"), encoding="utf-8")
    (folder / "tsconfig.json").write_text(
        json.dumps(
            {
                "extends": "../../tsconfig.json",
                "compilerOptions": {"rootDir": ".", "outDir": ".", "declaration": False},
                "files": ["readme.mts"],
                "include": [],  # not the package's src: the README imports dist/
            }
        ),
        encoding="utf-8",
    )
    build = subprocess.run(
        [node, str(TS / "node_modules" / "typescript" / "bin" / "tsc"), "-p", str(folder)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert build.returncode == 0, f"the README's TypeScript does not compile:\n{build.stdout}"
    run = subprocess.run(
        [node, str(folder / "readme.mjs")],
        cwd=REPO,
        env=readme_env(service),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, f"the README's TypeScript failed:\n{run.stdout}\n{run.stderr}"
    readme_printed(run.stdout)

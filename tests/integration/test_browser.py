"""The recognition page in a real browser: headless Chromium, driven by Playwright, against a
real ``affirl serve`` on loopback with keyed reads.

The page is loaded, a bundled sample is chosen and recognised; the ranking, the timeline and
the weights must be drawn, the intent shown must be the API's own answer for the same body,
the console must stay free of errors and no request may leave the server's origin. A
screenshot is saved under the test's temporary folder, and also to ``AFFIRL_UI_SCREENSHOT``
when that is set (the README's docs/ui.png is made so). Skipped only where no Chromium is
installed (``make install`` installs Debian's ``chromium`` as root).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import pytest
from live import Server

from service.data import SAMPLE_DEMOS

KEY = "browser-write-key"
READ_KEY = "browser-read-key"
# relations and labelled segments: recognised at the symbolic level with the hands' relations
# drawn beneath, and streamed at the qualitative level
SAMPLE = "0510180342"
# As the machine's notes advise for a closed network: without the background-networking
# flags Chromium keeps trying hosts it cannot reach.
CHROMIUM_FLAGS = [
    "--no-sandbox",  # as root, Chromium refuses to start with its sandbox
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def chromium() -> str | None:
    found = os.environ.get("AFFIRL_CHROMIUM")
    if found:
        return found
    return next(filter(None, map(shutil.which, ("chromium", "chromium-browser"))), None)


@pytest.fixture(scope="module")
def browser_path() -> str:
    path = chromium()
    if path is None:
        pytest.skip(
            "no Chromium installed (chromium or chromium-browser on PATH, or AFFIRL_CHROMIUM): "
            "`apt-get install chromium`; `make install` does it when run as root"
        )
    return path


@contextmanager
def browser_page(browser_path: str, errors: list[str]) -> Iterator[Any]:
    """A page of a headless Chromium whose console errors and page errors go to ``errors``."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=browser_path, args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page(viewport={"width": 1200, "height": 900})
            page.set_default_timeout(120_000)  # the machine may be busy with other tests
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            yield page
        finally:
            browser.close()


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    logs = tmp_path_factory.mktemp("logs")
    with Server(
        tmp_path_factory.mktemp("store"),
        logs / "server.log",
        key=KEY,
        # the Breakfast world's model too, learned from its sample after the default model
        env={"AFFIRL_READ_KEY": READ_KEY, "AFFIRL_SAMPLE_MODELS": "true"},
        levels="symbolic,qualitative",  # a stream is recognised below the symbolic level
    ) as live:
        live.wait_ready()
        yield live


def test_the_page_draws_the_recognition_the_api_gives(
    browser_path: str,  # first: without a browser, no server is started to be skipped
    server: Server,
    tmp_path: Path,
) -> None:
    body = {"demonstration": json.loads((SAMPLE_DEMOS / f"{SAMPLE}.json").read_text())}
    answer = httpx.post(
        f"{server.url}/recognize", json=body, headers={"X-API-Key": READ_KEY}, timeout=120
    ).json()

    errors: list[str] = []
    elsewhere: list[str] = []
    with browser_page(browser_path, errors) as page:
        page.on(
            "request",
            lambda r: (
                None
                if r.url.startswith((server.url + "/", "data:", "blob:"))
                else elsewhere.append(r.url)
            ),
        )
        page.goto(f"{server.url}/")  # redirected to /ui

        # reads are keyed: without the key the page says so, readably
        problem = page.locator("#problem")
        problem.wait_for(state="visible")
        assert "X-API-Key" in problem.inner_text()
        errors.clear()  # the 401s the browser logged are the point of this step
        page.fill("#key", READ_KEY)
        page.press("#key", "Tab")  # leaving the field changes it: the page reads again
        page.wait_for_selector(f"#sample option[value='{SAMPLE}']", state="attached")
        # each option says its activity: the closed list shows the option, not its group
        option = page.inner_text(f"#sample option[value='{SAMPLE}']")
        assert option.startswith(f"{body['demonstration']['intent']} · {SAMPLE} · ")

        page.select_option("#sample", SAMPLE)
        page.click("#run")
        page.wait_for_function(
            "() => document.querySelector('#ranking .rank-row')"
            " || !document.querySelector('#problem').hidden"
        )
        assert problem.is_hidden(), problem.inner_text()
        page.wait_for_selector("#weights .weight-row")  # drawn once the model is read

        shown = page.get_attribute("#verdict .verdict", "data-intent")
        assert shown == answer["intent"]
        ranking = page.eval_on_selector_all(
            "#ranking .rank-row", "rows => rows.map(r => r.dataset.intent)"
        )
        assert ranking == [r["intent"] for r in answer["ranking"]]
        decided = "decided" if answer["decided"] else "undecided"
        assert page.inner_text("#verdict .badge") == decided

        steps = page.eval_on_selector_all(
            "#timeline g.step", "bands => bands.map(b => b.dataset.action)"
        )
        assert steps == [s["action"] for s in answer["trajectory"]["steps"]]
        pairs = page.eval_on_selector_all(
            "#timeline g.relation-row", "rows => rows.map(r => r.dataset.pair)"
        )
        assert "right_hand|o1" in pairs and "left_hand|o2" in pairs
        assert page.locator("#timeline rect.qdc-touch").count() > 0
        assert page.locator("#drivers .driver-row").count() == len(answer["drivers"])

        assert page.input_value("#sample") == SAMPLE  # the reads again kept the choice

        shot = tmp_path / "ui.png"
        page.screenshot(path=shot, full_page=True)
        assert shot.stat().st_size > 10_000
        target = os.environ.get("AFFIRL_UI_SCREENSHOT")
        if target:
            page.screenshot(path=target, full_page=True)

        # the model's reward plot, fetched with the key
        page.click("#model-list button.link")
        page.wait_for_function("() => document.querySelector('#model-plot img')?.naturalWidth > 0")
        assert errors == []

        # a file that is no demonstration: the problem names the field, nothing is thrown
        page.set_input_files(
            "#file",
            files=[
                {
                    "name": "bad.json",
                    "mimeType": "application/json",
                    "buffer": b'{"schema": "demonstration/v1", "id": "x"}',
                }
            ],
        )
        page.click("#run")
        problem.wait_for(state="visible")
        assert "demonstration.objects" in problem.inner_text()
        # the sample's recognition is not left under the file's problem as if it were its
        assert page.locator("#result").is_hidden()
        assert page.locator("#verdict .verdict").is_hidden()
    assert elsewhere == []
    assert not [e for e in errors if "Failed to load resource" not in e]  # only the 422


def test_the_page_follows_a_stream(browser_path: str, server: Server) -> None:
    """ "Play as a stream" sends the sample's relations 30 frames at a time and redraws after
    each answer; the last drawing is /recognize's answer on the whole demonstration."""
    demo = json.loads((SAMPLE_DEMOS / f"{SAMPLE}.json").read_text())
    answer = httpx.post(
        f"{server.url}/recognize",
        json={"demonstration": demo, "level": "qualitative"},
        headers={"X-API-Key": READ_KEY},
        timeout=120,
    ).json()
    errors: list[str] = []
    with browser_page(browser_path, errors) as page:
        page.goto(f"{server.url}/ui")
        page.wait_for_selector("body[data-ready='true']", state="attached")
        page.fill("#key", READ_KEY)
        page.press("#key", "Tab")
        page.wait_for_selector(f"#sample option[value='{SAMPLE}']", state="attached")
        page.select_option("#sample", SAMPLE)
        page.click("#stream")
        page.wait_for_function(
            "() => document.querySelector('#status').textContent.startsWith('stream: ')"
        )
        # drawn while it runs: a provisional ranking before the last frame
        assert page.locator("#ranking .rank-row").count() > 0
        page.wait_for_function(
            "() => document.querySelector('#status').textContent.startsWith('stream ended')"
            " || !document.querySelector('#problem').hidden"
        )
        assert page.locator("#problem").is_hidden(), page.inner_text("#problem")
        assert page.get_attribute("#verdict .verdict", "data-intent") == answer["intent"]
        steps = page.eval_on_selector_all(
            "#timeline g.step", "bands => bands.map(b => b.dataset.action)"
        )
        assert steps == [s["action"] for s in answer["trajectory"]["steps"]]
    assert [e for e in errors if "Failed to load resource" not in e] == []


def test_the_page_recognises_and_streams_a_breakfast_sample(
    browser_path: str, server: Server
) -> None:
    """A sample of the second world: choosing it chooses the model learned from that world's
    sample; recognised, the page shows the API's answer; played as a stream of segments, it
    ends with the same answer."""
    headers = {"X-API-Key": READ_KEY}
    deadline = time.monotonic() + 600  # trained in the background after /ready
    while httpx.get(f"{server.url}/models/breakfast", headers=headers).status_code != 200:
        assert time.monotonic() < deadline, "the Breakfast sample's model was not trained"
        time.sleep(2)
    samples = httpx.get(f"{server.url}/samples", headers=headers).json()["samples"]
    sample = next(s for s in samples if s["world"] == "breakfast" and s["intent"] == "juice")
    assert sample["model"] == "breakfast"
    demo = httpx.get(f"{server.url}/samples/{sample['id']}", headers=headers).json()
    answer = httpx.post(
        f"{server.url}/recognize",
        json={"demonstration": demo, "model": "breakfast"},
        headers=headers,
        timeout=120,
    ).json()
    assert answer["model"] == "breakfast"
    errors: list[str] = []
    with browser_page(browser_path, errors) as page:
        page.goto(f"{server.url}/ui")
        page.wait_for_selector("body[data-ready='true']", state="attached")
        page.fill("#key", READ_KEY)
        page.press("#key", "Tab")
        page.wait_for_selector(f"#sample option[value='{sample['id']}']", state="attached")
        page.wait_for_selector("#model option[value='breakfast']", state="attached")
        page.select_option("#sample", sample["id"])
        assert page.input_value("#model") == "breakfast"
        page.click("#run")
        page.wait_for_function(
            "() => document.querySelector('#ranking .rank-row')"
            " || !document.querySelector('#problem').hidden"
        )
        assert page.locator("#problem").is_hidden(), page.inner_text("#problem")
        assert page.get_attribute("#verdict .verdict", "data-intent") == answer["intent"]
        page.click("#stream")
        page.wait_for_function(
            "() => document.querySelector('#status').textContent.startsWith('stream ended')"
            " || !document.querySelector('#problem').hidden"
        )
        assert page.locator("#problem").is_hidden(), page.inner_text("#problem")
        assert "segments" in page.inner_text("#status")
        assert page.get_attribute("#verdict .verdict", "data-intent") == answer["intent"]
        steps = page.eval_on_selector_all(
            "#timeline g.step", "bands => bands.map(b => b.dataset.action)"
        )
        assert steps == [s["action"] for s in answer["trajectory"]["steps"]]
    assert [e for e in errors if "Failed to load resource" not in e] == []


# what each page draws per operation, and how that names the operation
_OPERATIONS = {
    "/docs": (
        ".opblock",
        "ops => ops.map(o => o.querySelector('.opblock-summary-method').textContent.toLowerCase()"
        " + ' ' + o.querySelector('.opblock-summary-path').dataset.path)",
    ),
    "/redoc": (
        "[data-section-id^='operation/']",
        "ops => ops.map(o => o.dataset.sectionId.slice('operation/'.length))",
    ),
}


@pytest.mark.parametrize("page_path", sorted(_OPERATIONS))
def test_the_api_docs_render_every_operation(
    browser_path: str, server: Server, page_path: str
) -> None:
    """Swagger UI and ReDoc render the service's OpenAPI 3.1 document, every operation of it,
    from the service's own assets: no request leaves its origin, the console stays clean."""
    document = httpx.get(f"{server.url}/openapi.json").json()
    operations = [
        (method, path, operation["operationId"])
        for path, methods in document["paths"].items()
        for method, operation in methods.items()
    ]
    expected = {
        "/docs": sorted(f"{method} {path}" for method, path, _ in operations),
        "/redoc": sorted(operation_id for _, _, operation_id in operations),
    }[page_path]
    selector, names = _OPERATIONS[page_path]
    errors: list[str] = []
    elsewhere: list[str] = []
    with browser_page(browser_path, errors) as page:
        page.on(
            "request",
            lambda r: (
                None
                if r.url.startswith((server.url + "/", "data:", "blob:"))
                else elsewhere.append(r.url)
            ),
        )
        page.goto(f"{server.url}{page_path}")
        page.wait_for_selector(selector)
        assert sorted(page.eval_on_selector_all(selector, names)) == expected
        text = page.inner_text("body")
        assert "Unable to render" not in text
        assert '"^' not in text  # no request sample made of a pattern
    assert elsewhere == []
    assert errors == []


# The streams page's WebSocket examples, run as written against the server above (keyed reads).
STREAMS = Path(__file__).resolve().parents[2] / "docs" / "streams.md"
STREAMED = "0510182019"  # the demonstration the examples follow


def _readme_block(language: str, marker: str) -> str:
    """docs/streams.md's ``language`` block that contains ``marker``."""
    blocks = re.findall(rf"^```{language}\n(.*?)^```$", STREAMS.read_text(), re.S | re.M)
    (block,) = [b for b in blocks if marker in b]
    return block


def _streamed_intent(server: Server) -> str:
    demo = json.loads((SAMPLE_DEMOS / f"{STREAMED}.json").read_text())
    r = httpx.post(
        f"{server.url}/recognize",
        json={"demonstration": demo, "level": "qualitative"},
        headers={"X-API-Key": READ_KEY},
        timeout=120,
    )
    return r.json()["intent"]


def test_the_python_websocket_example_follows_a_stream(server: Server) -> None:
    code = _readme_block("python", "websockets.sync.client")
    run = subprocess.run(
        [sys.executable, "-c", code],
        cwd=STREAMS.parents[1],
        env={
            **os.environ,
            "AFFIRL_SERVICE": server.url.removeprefix("http://"),
            "AFFIRL_READ_KEY": READ_KEY,
        },
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    frames, intent = run.stdout.split("\n")[-2].split()
    demo = json.loads((SAMPLE_DEMOS / f"{STREAMED}.json").read_text())
    assert int(frames) == len(demo["relations"])
    assert intent == _streamed_intent(server)  # the stream's end is /recognize's answer


def test_the_browser_websocket_example_follows_a_stream(browser_path: str, server: Server) -> None:
    from playwright.sync_api import sync_playwright

    code = _readme_block("js", "new WebSocket(")
    placeholder = 'const key = "";'
    assert placeholder in code  # where a reader puts the read key
    code = code.replace(placeholder, f"const key = {json.dumps(READ_KEY)};")
    demo = json.loads((SAMPLE_DEMOS / f"{STREAMED}.json").read_text())
    printed: list[str] = []
    errors: list[str] = []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=browser_path, args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page()
            page.set_default_timeout(120_000)
            page.on("console", lambda m: (errors if m.type == "error" else printed).append(m.text))
            page.goto(f"{server.url}/ui")  # the service's origin, its page's policy
            done = f"{len(demo['relations'])} "
            with page.expect_console_message(lambda m: m.text.startswith(done)):
                page.evaluate(f"async (demo) => {{ {code} }}", demo)
        finally:
            browser.close()
    # the page's own reads without its key field filled are 401s; nothing else may fail
    assert [e for e in errors if "Failed to load resource" not in e] == []
    last = next(t for t in reversed(printed) if t.startswith(f"{len(demo['relations'])} "))
    assert last.split()[1] == _streamed_intent(server)

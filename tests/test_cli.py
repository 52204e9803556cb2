import json
import shutil
import subprocess
import sys
from pathlib import Path

import httpx
import pytest
from api_support import DEMOS, SYMBOLIC, stable
from fastapi.testclient import TestClient

from service.cli import build_parser, main
from service.data import SAMPLE_DEMOS
from service.worlds import load_world


def test_help_explains_every_command(capsys):
    for command in (
        [],
        ["evaluate"],
        ["learn-mln"],
        ["trajectory"],
        ["synth"],
        ["convert"],
        ["bench"],
        ["serve"],
        ["recognize"],
        ["openapi"],
    ):
        try:
            main([*command, "--help"])
        except SystemExit as exc:
            assert exc.code == 0
        out = capsys.readouterr().out
        assert "usage: affirl" in out


def test_every_command_has_a_description_and_every_option_a_help_text():
    import argparse

    from service.cli import build_parser

    (commands,) = (a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, command in commands.choices.items():
        assert command.description, f"affirl {name} has no description"
        silent = [a.dest for a in command._actions if a.help is None]
        assert not silent, f"affirl {name}: no help text for {silent}"


def test_console_script_runs():
    out = subprocess.run(
        [sys.executable, "-m", "service.cli", "--help"], capture_output=True, text=True, check=True
    ).stdout
    assert "evaluate" in out and "synth" in out


def test_trajectory_of_a_labelled_demonstration(capsys):
    assert main(["trajectory", str(SAMPLE_DEMOS / "1204144410.json")]) == 0
    out = capsys.readouterr().out
    assert "11 steps at the symbolic level" in out and "placing" in out


@pytest.mark.java  # HermiT reasons the ontology
def test_evaluate_writes_json_and_prints_a_table(tmp_path, capsys):
    data = tmp_path / "demos"
    data.mkdir()
    for name in (
        "0510175829",
        "0510175855",
        "0510175921",
        "1204144410",
        "1204144736",
        "1204145234",
    ):
        shutil.copy(SAMPLE_DEMOS / f"{name}.json", data)
    out = tmp_path / "out.json"
    assert main(["evaluate", str(data), "--level", "symbolic", "--json", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    result = json.loads(out.read_text())
    assert result["n"] == 6 and f"{result['n']}" in printed
    assert "picking_objects" in printed
    assert result["early"] is None  # only with --early

    plots = tmp_path / "plots"
    argv = ["evaluate", str(data), "--early", "--json", str(out), "--plots", str(plots)]
    assert main([*argv, "--quiet"]) == 0
    early = json.loads(out.read_text())["early"]
    assert early["fractions"] == [0.1, 0.25, 0.5, 0.75, 1.0] and early["n"] == 6
    assert early["accuracy"][-1] == result["accuracy"]
    assert (plots / "symbolic_likelihood_early.png").read_bytes()[:4] == b"\x89PNG"
    assert "median fraction observed" in capsys.readouterr().out


def test_evaluate_without_contact_events_reaches_the_recognizer(monkeypatch):
    from service import evaluation

    seen = {}

    def fake_evaluate(demos, options, **kwargs):
        seen["recognizer"] = options.recognizer
        raise SystemExit(0)

    monkeypatch.setattr(evaluation, "evaluate", fake_evaluate)
    data = str(SAMPLE_DEMOS / "1204144410.json")
    with pytest.raises(SystemExit):
        main(["evaluate", data, "--no-contact-events", "--method", "ahp", "--quiet"])
    model = seen["recognizer"]()
    assert model.method == "ahp" and model.features.events == ()
    with pytest.raises(SystemExit, match="nn baseline"):
        main(["evaluate", data, "--no-contact-events", "--method", "nn"])
    seen.clear()
    with pytest.raises(SystemExit):
        main(["evaluate", data, "--quiet"])
    assert seen["recognizer"] is None  # evaluate()'s own default


@pytest.mark.java  # HermiT reasons the ontology
def test_bench_mln_part_writes_timings_ratios_and_targets(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert (
        main(
            [
                "bench",
                "--only",
                "mln",
                "--segments",
                "4",
                "--naive-queries",
                "1",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    report = json.loads(out.read_text())
    timings = {t["name"]: t for t in report["mln"]["timings"]}
    cold, cached = timings["action query, adapter cold"], timings["action query, adapter cached"]
    assert (
        cold["n"] == cached["n"] == 4
        and timings["action query, naive pracmln (MLNQuery, MC-SAT)"]["n"] == 1
    )
    assert cached["median_s"] < cold["median_s"]
    assert report["mln"]["ratios"]["adapter cold / adapter cached"] > 1
    [target] = report["targets"]
    assert target["name"] == "cached MLN query vs naive pracmln" and "met" in target
    assert "targets" in capsys.readouterr().out


@pytest.mark.java  # HermiT reasons the ontology
def test_bench_mln_learning_part_times_both_ways_and_compares_the_weights(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert (
        main(
            [
                "bench",
                "--only",
                "mln-learning",
                "--learning-demos",
                "1",
                "--learning-rounds",
                "1",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    part = json.loads(out.read_text())["mln-learning"]
    assert [t["n"] for t in part["timings"]] == [1, 1, 1, 1]
    assert part["same_weights"] == {"action": True, "affordance": True}
    assert all(n > 1 for n in part["databases"].values())
    assert set(part["naive_over_adapter"]) == {"action", "affordance"}
    assert "same weights: yes" in capsys.readouterr().out


def test_evaluate_reports_an_empty_folder(tmp_path, capsys):
    try:
        main(["evaluate", str(tmp_path), "--quiet"])
    except SystemExit as exc:
        assert "no demonstration could be loaded" in str(exc)


def test_learn_mln_never_writes_into_the_package(tmp_path, capsys):
    """The package's mln_rules/ holds the weights the service uses: learn-mln writes only
    where --out says, and --out may not be that folder."""
    shipped = {p: p.read_bytes() for p in load_world().rules_dir.glob("*.learned.mln")}
    with pytest.raises(SystemExit) as exit_:
        main(["learn-mln", str(SAMPLE_DEMOS)])
    assert exit_.value.code == 2 and "--out" in capsys.readouterr().err
    assert main(["learn-mln", str(SAMPLE_DEMOS), "--out", str(load_world().rules_dir / ".")]) == 2
    assert "is a bundled world's rules/" in capsys.readouterr().err
    assert (
        shipped
        and {p: p.read_bytes() for p in load_world().rules_dir.glob("*.learned.mln")} == shipped
    )


@pytest.mark.java  # HermiT reasons the ontology
def test_learn_mln_warns_about_labels_the_ontology_rules_out(tmp_path, capsys):
    demo = json.loads((SAMPLE_DEMOS / "1204150645.json").read_text())  # microwave and box
    demo["segments"][0]["affordances"] = {"o1": "movable"}  # a microwave is not movable
    data = tmp_path / "demos"
    data.mkdir()
    (data / "demo.json").write_text(json.dumps(demo))
    assert main(["learn-mln", str(data), "--out", str(tmp_path / "mln")]) == 0
    captured = capsys.readouterr()
    assert "warning: 1204150645 frames" in captured.err
    assert "o1 (microwave) is labelled movable" in captured.err
    assert (tmp_path / "mln" / "action.learned.mln").is_file()


@pytest.mark.java  # HermiT reasons the ontology
def test_evaluate_learns_from_a_cad120_annotation_root_and_tests_on_files(tmp_path, capsys):
    from service.data import SAMPLE_ROOT

    train = tmp_path / "train"
    shutil.copytree(SAMPLE_ROOT / "Subject1_annotations", train / "Subject1_annotations")
    test = tmp_path / "test"
    test.mkdir()
    for path in SAMPLE_DEMOS.glob("*.json"):
        if json.loads(path.read_text())["subject"] == "Subject3":
            shutil.copy(path, test)
    out = tmp_path / "out.json"
    assert (
        main(
            [
                "evaluate",
                str(test),
                "--train",
                str(train),
                "--level",
                "symbolic",
                "--quiet",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    result = json.loads(out.read_text())
    assert result["protocol"] == "split" and result["n"] == 28
    assert result["folds"][0]["train"] == ["Subject1"]
    assert result["baseline"]["name"] == "1-NN over label bags"
    assert "test set    Subject1" in printed
    with pytest.raises(
        SystemExit, match="no test demonstration carries an intent and the relations"
    ):
        main(["evaluate", str(train), "--train", str(test), "--level", "qualitative", "--quiet"])


@pytest.mark.java  # HermiT reasons the ontology
def test_evaluate_and_trajectory_warn_of_a_resolved_boundary_glitch(tmp_path, capsys):
    from service.data import SAMPLE_ANNOTATIONS

    subject = tmp_path / "Subject1_annotations"
    for activity in ("arranging_objects", "picking_objects"):
        shutil.copytree(SAMPLE_ANNOTATIONS / activity, subject / activity)
    labeling = subject / "arranging_objects" / "labeling.txt"
    lines = labeling.read_text().splitlines()
    lines[2] = lines[2].replace("0510175411,93,", "0510175411,92,")  # starts on line 2's end
    labeling.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out.json"
    assert (
        main(["evaluate", str(tmp_path), "--level", "symbolic", "--json", str(out), "--quiet"]) == 0
    )
    err = capsys.readouterr().err
    assert f"warning: {labeling}:3: video 0510175411: segments[2].start: 92 moved to 93" in err
    assert json.loads(out.read_text())["n"] == 6  # the glitched video is evaluated too

    demo = json.loads((SAMPLE_DEMOS / "1204144410.json").read_text())
    demo["segments"][1]["start"] = demo["segments"][0]["end"]
    path = tmp_path / "glitch.json"
    path.write_text(json.dumps(demo, indent=1))
    assert main(["trajectory", str(path)]) == 0
    printed = capsys.readouterr()
    assert "11 steps at the symbolic level" in printed.out
    assert f"warning: {path}:" in printed.err and "segments[1].start: 61 moved to 62" in printed.err


def test_recognize_tells_a_near_miss_at_the_path_in_the_file(tmp_path, capsys):
    demo = json.loads((SAMPLE_DEMOS / "1204144410.json").read_text())
    demo["segment"] = demo.pop("segments")
    path = tmp_path / "typo.json"
    path.write_text(json.dumps(demo))
    assert main(["recognize", str(path), "--models", str(tmp_path / "store")]) == 1
    err = capsys.readouterr().err
    # the service's path for the file sent as it is (affirl recognize --server sends it so)
    assert "\n  body.segment: Extra inputs are not permitted; did you mean 'segments'?" in err
    assert "demonstration.segment" not in err


@pytest.mark.java
def test_recognize_says_where_it_stores_the_default_model(tmp_path, capsys, monkeypatch):
    """The first in-process recognition, which a user waits for, says which store the default
    model is trained into, and gives no time it did not measure; later ones train nothing."""
    monkeypatch.setenv("AFFIRL_DEFAULT_LEVELS", "symbolic")
    store = tmp_path / "store"
    demo = str(SAMPLE_DEMOS / "1204144410.json")
    assert main(["recognize", demo, "--models", str(store)]) == 0
    first = capsys.readouterr()
    assert f"training the default model from the bundled sample into {store}" in first.err
    assert "minute" not in first.err and "second" not in first.err
    assert "stacking_objects" in first.out
    assert main(["recognize", demo, "--models", str(store)]) == 0
    assert "training" not in capsys.readouterr().err


def test_replay_of_segments_only_streams_them_and_says_what_is_missing(tmp_path, capsys):
    """Labelled segments alone are streamed at the symbolic level (as an action segmenter
    sends them); a level the file has nothing for is said, and a file with nothing to
    stream too."""
    demo = json.loads((SAMPLE_DEMOS / "1204144410.json").read_text())
    demo = {k: v for k, v in demo.items() if k not in ("relations", "frames")}
    path = tmp_path / "labels.json"
    path.write_text(json.dumps(demo))
    # no service there: the stream is opened at the symbolic level, and that is refused
    assert main(["replay", str(path), "--server", "http://127.0.0.1:9"]) == 1
    assert "cannot reach" in capsys.readouterr().err
    assert main(["replay", str(path), "--level", "metric", "--server", "http://127.0.0.1:9"]) == 1
    assert "no frames to stream at the metric level (--level metric)" in capsys.readouterr().err
    empty = tmp_path / "objects.json"
    empty.write_text(json.dumps({k: v for k, v in demo.items() if k != "segments"}))
    assert main(["replay", str(empty), "--server", "http://127.0.0.1:9"]) == 1
    assert "neither relations, frames nor segments" in capsys.readouterr().err


def test_cli_openapi_and_help(tmp_path: Path, capsys) -> None:
    parser = build_parser()
    out = tmp_path / "openapi.json"
    args = parser.parse_args(["openapi", "--out", str(out)])
    assert args.func(args) == 0
    document = json.loads(out.read_text())
    assert {"/recognize", "/advice/action", "/models", "/jobs/{job_id}", "/ready"} <= set(
        document["paths"]
    )
    for command in ("serve", "recognize", "openapi"):
        with pytest.raises(SystemExit):
            parser.parse_args([command, "--help"])
        assert "usage" in capsys.readouterr().out


def test_cli_recognize_through_the_app(
    client: TestClient, tmp_path: Path, monkeypatch, capsys
) -> None:
    """``affirl recognize FILE --server URL`` prints the ranking; httpx is pointed at the
    in-process app."""
    path = tmp_path / "demo.json"
    path.write_text(json.dumps(DEMOS[SYMBOLIC]))
    monkeypatch.setattr(
        httpx,
        "post",
        lambda url, **kw: client.post(
            "/recognize", **{k: v for k, v in kw.items() if k in ("json", "params", "headers")}
        ),
    )
    args = build_parser().parse_args(
        ["recognize", str(path), "--server", "http://x", "--method", "likelihood"]
    )
    assert args.func(args) == 0
    printed = capsys.readouterr().out.splitlines()
    assert "taking_food" in printed[0]
    assert "  key object (key:* features): o1 (microwave)" in printed
    args = build_parser().parse_args(
        ["recognize", str(path), "--server", "http://x", "--model", "nope"]
    )
    assert args.func(args) == 1
    assert "unknown model" in capsys.readouterr().err


def test_cli_recognize_in_process(client: TestClient, tmp_path: Path, monkeypatch, capsys) -> None:
    """Without --server the command runs the backend here, on the given model store."""
    path = tmp_path / "demo.json"
    path.write_text(json.dumps(DEMOS[SYMBOLIC]))
    monkeypatch.setenv("AFFIRL_DEFAULT_LEVELS", "symbolic")
    monkeypatch.setenv("AFFIRL_RULES_DIR", str(load_world().rules_dir))
    store = client.app.state.settings.models
    args = build_parser().parse_args(
        ["recognize", str(path), "--models", str(store), "--method", "likelihood", "--json"]
    )
    assert args.func(args) == 0
    answer = json.loads(capsys.readouterr().out)
    served = client.post(
        "/recognize", json={"demonstration": DEMOS[SYMBOLIC], "method": "likelihood"}
    ).json()
    assert stable(answer) == stable(served)

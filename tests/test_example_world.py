"""docs/worlds.md's worked example, docs/examples/worlds/warehouse: the vocabulary the doc
states is what read_world reads, and HermiT reasons its O-PrO module into the affordances its
labels say."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from service.data.loaders import detect_and_load
from service.worlds import World, WorldError, read_world

EXAMPLE = Path(__file__).resolve().parents[1] / "docs" / "examples" / "worlds" / "warehouse"


@pytest.fixture(scope="module")
def world() -> World:
    return read_world(EXAMPLE)


def test_the_example_reads_as_the_doc_states(world: World) -> None:
    assert world.name == "warehouse"
    assert world.intents == ("count_stock", "pack_order", "receive_goods")
    assert world.object_types == ("box", "cart", "item", "pallet", "scanner", "shelf")
    assert dict(world.actions) == {
        "reaching": "reachable",
        "picking": "movable",
        "carrying": "movable",
        "placing": "placeable",
        "opening": "openable",
        "sealing": "closeable",
        "scanning": "scannable",
        "pushing": "pushable",
        "null": None,
    }
    assert world.normalise_action("taping") == "sealing"
    assert world.normalise_affordance("closable") == "closeable"
    assert world.reward_affordances == (
        "movable", "placeable", "containable", "openable", "closeable", "scannable", "pushable",
    )  # fmt: skip
    assert world.complements == {"scannable": "scanner", "scanner": "scannable"}
    assert (world.idle_action, world.idle_labels, world.names_every_object) == (
        "null",
        {"background"},
        True,
    )
    assert len(world.labels) == 13
    assert world.labels["scan_box"].objects == {"box": "scannable", "scanner": "scanner"}
    # a labels-only world: no rules/ folder, so the core templates of mln_rules/ stand in
    assert not world.rules_dir.exists() and world.templates_dir.name == "mln_rules"
    assert [p.name for p in world.ontology] == ["warehouse.owl"]
    assert world.intent_labels == {
        "countstock": "count_stock", "packorder": "pack_order", "receivegoods": "receive_goods",
    }  # fmt: skip
    assert world.sample == EXAMPLE / "labels"


def test_the_example_label_files_load_as_its_demonstrations(world: World) -> None:
    report = detect_and_load(EXAMPLE / "labels", strict=True, world=world)
    assert report.world == "warehouse" and not report.issues
    demos = report.demonstrations
    assert sorted({d.subject for d in demos}) == ["P1", "P2", "P3", "P4"]
    assert sorted(d.intent for d in demos) == sorted(world.intents * 4)
    packing = next(d for d in demos if d.id == "P1_packorder.cam01")
    assert [s.action for s in packing.segments][:3] == ["null", "picking", "opening"]
    assert packing.segments[1].affordances == {"scanner": "movable"}


@pytest.mark.java
def test_hermit_reasons_the_example_into_what_its_labels_say(world: World) -> None:
    from service.advisor.ontology import OntologyKB

    kb = OntologyKB.load(world=EXAMPLE)
    assert kb.reasoned and kb.known_types == list(world.object_types)
    for label, rule in world.labels.items():
        for kind, affordance in rule.objects.items():
            assert affordance in kb.object(kind).affordances, (label, kind)
    # the module's own defined classes, inferred from the parts, never asserted
    assert "ScannableThing" in kb.object("item").inferred_classes
    assert "BarcodeScanner" in kb.object("scanner").inferred_classes
    assert "WheeledThing" in kb.object("cart").inferred_classes
    # and the core's: a cardboard box with a hinged flap opens, closes, holds and is carried
    assert {"openable", "closeable", "containable", "movable"} <= kb.object("box").affordances
    assert "movable" not in kb.object("cart").affordances  # heavy: pushed, not lifted
    assert world.use_of(kb.object("pallet").affordances) == "Offers(scrubbable)"


@pytest.mark.parametrize(
    "line, edited, said",
    [
        (
            'pushing = "pushable"',
            'pushing = "pushabel"',
            "[actions]: unknown affordance 'pushabel'; did you mean 'pushable'?",
        ),
        (
            'taping = "sealing"',
            'taping = "seal"',
            "[action_aliases]: unknown action 'seal'; did you mean 'sealing'?",
        ),
    ],
)
def test_a_typo_in_the_example_names_its_table_and_the_nearest_name(
    tmp_path: Path, line: str, edited: str, said: str
) -> None:
    """As docs/worlds.md says: the file, the table, and the name meant."""
    shutil.copytree(EXAMPLE, tmp_path / "warehouse")
    toml = tmp_path / "warehouse" / "world.toml"
    assert line in toml.read_text()
    toml.write_text(toml.read_text().replace(line, edited))
    with pytest.raises(WorldError) as exc:
        read_world(tmp_path / "warehouse")
    assert str(exc.value).startswith(f"{toml} {said}")

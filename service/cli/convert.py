"""``affirl convert``: any layout the loaders read, written as demonstration/v1 files (one per
demonstration), so that what a user has can be POSTed to /recognize and /models."""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path
from typing import Any

from service.cli.data import add_data_argument, load_data

# what a loader's source says, for the user (any world's label files read as Breakfast's are)
LAYOUTS = {
    "breakfast": "label files in the Breakfast layouts",
    "cad120": "CAD-120 annotations",
    "demonstration/v1": "demonstration/v1 files",
    "cad120+demonstration/v1": "CAD-120 annotations joined with demonstration/v1 files",
}

EXAMPLES = """\
examples:
  # the bundled Breakfast sample (coarse segmentations), one file per person's breakfast
  affirl convert service/data/breakfast/ breakfast-json/

  # CAD-120 annotations (SubjectN_annotations folders), read in the cad120 world
  affirl convert ~/CAD-120/annotations/ cad120-json/

  # label files of a world of one's own (docs/worlds.md), read with its [labels.map]
  affirl convert docs/examples/worlds/warehouse/labels/ warehouse-json/ \
      --world docs/examples/worlds/warehouse

  # demonstration/v1 files of that world, checked and with its aliases resolved
  affirl convert recordings/ checked/ --world ./warehouse --strict

  # then, e.g.: curl -X POST localhost:8000/recognize -H 'content-type: application/json' \\
  #   -d @breakfast-json/P16_cereals.cam01.stereo01.webcam01.webcam02.json
"""


def add_convert(sub: Any) -> None:
    cv = sub.add_parser(
        "convert",
        help="write demonstration/v1 JSON files from any layout the loaders read",
        description="Read DATA as the other commands do (CAD-120 annotation roots, Breakfast "
        "groundTruth or segmentation_coarse folders, demonstration/v1 folders) in its world "
        "(every action, affordance and object type checked, aliases replaced by the names "
        "they stand for) and write each demonstration to OUT/<id>.json, the body POST "
        "/recognize takes as it is (and POST /models in its 'demonstrations'). What the "
        "loaders skip or repair is printed as warnings. Existing files are not overwritten "
        "unless --force.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_data_argument(cv)
    cv.add_argument("out", type=Path, metavar="OUT", help="the folder to write (made if missing)")
    cv.add_argument("--force", action="store_true", help="overwrite files of the same names in OUT")
    cv.set_defaults(func=cmd_convert)


def cmd_convert(args: argparse.Namespace) -> int:
    report = load_data(args.data, args.strict, args.world)
    out: Path = args.out
    targets = [(demo, out / f"{demo.id}.json") for demo in report.demonstrations]
    # every file checked before any is written: a refusal leaves OUT as it was
    existing = [path for _, path in targets if path.exists()]
    if existing and not args.force:
        shown = ", ".join(p.name for p in existing[:3]) + (" ..." if len(existing) > 3 else "")
        raise ValueError(
            f"{len(existing)} of the {len(targets)} files already exist in {out} ({shown}); "
            "--force overwrites them"
        )
    out.mkdir(parents=True, exist_ok=True)
    for demo, path in targets:
        text = demo.model_dump_json(by_alias=True, exclude_none=True, indent=2) + "\n"
        _write_atomically(path, text)
    layout = LAYOUTS.get(report.source, report.source)
    print(
        f"wrote {len(targets)} demonstration/v1 files to {out} (world {report.world!r}, "
        f"from {layout})"
    )
    return 0


def _write_atomically(path: Path, text: str) -> None:
    """``text`` to ``path`` by a rename, so an interrupted run never leaves half a file that a
    later run would refuse to overwrite or a loader would report as malformed."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise

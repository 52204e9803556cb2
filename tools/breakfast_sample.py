"""Make the bundled Breakfast sample (service/data/breakfast/) from the dataset's frame labels.

    python tools/breakfast_sample.py /path/to/breakfast/groundTruth service/data/breakfast

Every ``P<person>_<camera>_P<person>_<activity>.txt`` of frame labels (one label per line)
becomes ``segmentation_coarse/P<person>/<camera>/P<person>_<activity>.txt`` of ``start-end
label`` lines, the dataset's own coarse-segmentation layout: the same labels, frames numbered
from 1, a line per run instead of a line per frame. Every camera is kept. The files are read
by the loader itself (service.data.breakfast_files.read_runs), so a label the world does not
know stops the conversion.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from service.data.breakfast_files import identify, read_runs
from service.data.reports import Issues
from service.worlds import load_world


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ground_truth", type=Path, help="the folder of frame-label files")
    parser.add_argument("out", type=Path, help="the sample's folder (service/data/breakfast)")
    args = parser.parse_args(argv)
    world = load_world("breakfast")
    issues = Issues(strict=True)
    written = 0
    for path in sorted(args.ground_truth.glob("*.txt")):
        found = identify(path)
        if found is None:
            continue
        person, camera, activity = found
        runs = read_runs(path, world, issues)
        assert runs is not None  # strict: a fault raised
        target = args.out / "segmentation_coarse" / person / camera / f"{person}_{activity}.txt"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text("".join(f"{r.start}-{r.end} {r.label}\n" for r in runs))
        written += 1
    print(f"{written} files written under {args.out / 'segmentation_coarse'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

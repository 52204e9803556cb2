"""What the tests compare of two answers: a stream's last answer and /recognize's."""

from __future__ import annotations


def comparable(recognition: dict) -> dict:
    """An answer without what differs between a stream's answer and /recognize's on the same
    demonstration: timings, the demonstration's id and echoed label, the open end's mark."""
    differ = ("timing", "demonstration_id", "labelled_intent")
    out = {k: v for k, v in recognition.items() if k not in differ}
    out["trajectory"] = dict(out["trajectory"], demonstration_id=None)
    out["trajectory"]["steps"] = [
        {k: v for k, v in step.items() if k != "provisional"} for step in out["trajectory"]["steps"]
    ]
    return out

"""The request checks the services share: size limits (413), a demonstration's names against
its model's world (422) and object types (404)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from service.api.problems import (
    InvalidInput,
    PayloadTooLarge,
    Unavailable,
    format_loc,
    outside_world,
    unknown,
)
from service.api.schemas import RequestObjects
from service.api.settings import Settings
from service.demonstration import Demonstration
from service.domain import Advisor
from service.errors import OutsideWorld
from service.worlds import World


class RequestChecks:
    """Checks of what a request asks for against the settings' limits and the Advisor's
    ontology, each raising the problem that answers it."""

    def __init__(self, settings: Settings, advisor: Advisor, advisor_world: World) -> None:
        self.settings = settings
        self.advisor = advisor
        self.advisor_world = advisor_world  # the world whose ontology the Advisor reasons

    def limits(self, demo: Demonstration, where: str) -> None:
        """413 for a demonstration over the frame or object limits."""
        self.count(
            len(demo.objects),
            self.settings.max_objects,
            f"{where}.objects",
            "objects",
            "AFFIRL_MAX_OBJECTS",
        )
        for part in ("frames", "relations", "segments"):
            items = getattr(demo, part) or []
            self.frame_count(len(items), f"{where}.{part}", part)
        self.count(
            len(demo.segments or []),
            self.settings.max_segments,
            f"{where}.segments",
            "segments",
            "AFFIRL_MAX_SEGMENTS",
        )

    def request_objects(
        self, objects: RequestObjects, world: World | None = None
    ) -> dict[str, str]:
        """A request's objects (id -> type), within the limit and of types the ontology
        knows (of ``world``, a model's: 422 naming its types and the nearest; else of the
        Advisor: 404), each unknown one named where the request has it."""
        self.object_count(objects)
        fields = [format_loc(("objects", *loc)) for loc in objects.locs]
        if world is not None and world != self.advisor_world:
            for kind, where in zip(objects.values(), fields, strict=True):
                if fault := world.object_type_fault(kind):
                    raise InvalidInput(
                        f"{where}: {fault}",
                        errors=[{"field": where, "reason": fault, "input": kind}],
                    )
        else:
            self.types(objects, fields)
        return dict(objects)

    def object_count(self, objects: Mapping[str, str]) -> None:
        """413 for more objects than AFFIRL_MAX_OBJECTS."""
        self.count(
            len(objects), self.settings.max_objects, "objects", "objects", "AFFIRL_MAX_OBJECTS"
        )

    def frame_count(self, n: int, field: str, what: str) -> None:
        """413 for more frames (relations, segments, steps) than AFFIRL_MAX_FRAMES."""
        self.count(n, self.settings.max_frames, field, what, "AFFIRL_MAX_FRAMES")

    @staticmethod
    def count(n: int, limit: int, field: str, what: str, variable: str) -> None:
        if n > limit:
            raise PayloadTooLarge(
                f"{field} has {n} {what}; the limit is {limit} ({variable})",
                limit=limit,
                size=n,
                field=field,
            )

    def in_world(
        self,
        demo: Demonstration,
        world: World,
        where: Sequence[str | int],
        served: Iterable[World] = (),
    ) -> Demonstration:
        """``demo`` read in the model's ``world`` (its aliases replaced); 422 naming, by
        field under ``where``, each action, affordance and object type the world lacks, and
        which of the other ``served`` worlds the demonstration is of, if one is."""
        try:
            return world.admit(demo)
        except OutsideWorld as exc:
            problem = outside_world(exc, where)
            fits = [w.name for w in served if w != world and _admits(w, demo)]
            if fits:
                problem.detail = (
                    f"the demonstration is of the {fits[0]} world, not of {world.name}, the "
                    f"model's: send the id of a {fits[0]} model (GET /models). {problem.detail}"
                )
            raise problem from None

    def object_types(self, demo: Demonstration, where: str) -> None:
        self.types(
            demo.object_types, [f"{where}.objects[{i}].type" for i in range(len(demo.objects))]
        )

    def types(self, objects: Mapping[str, str], fields: Sequence[str]) -> None:
        """404 naming the known types for an object type the ontology does not describe."""
        known = self.advisor.object_types()
        for (_, kind), where in zip(objects.items(), fields, strict=True):
            if kind not in known:
                raise unknown("object type", kind, known, where)

    def advisor_up(self) -> None:
        """503 when the Advisor failed to load (training needs its O-PrO classes)."""
        status = self.advisor.status()
        if status.get("state") == "failed":
            raise Unavailable(
                f"the Advisor is not available: {status.get('error')}",
                retry_after=60,
                title="Advisor unavailable",
            )


def _admits(world: World, demo: Demonstration) -> bool:
    try:
        world.admit(demo)
    except OutsideWorld:
        return False
    return True

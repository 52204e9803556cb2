"""Shared types and base classes of the API's models, and the problem documents."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    GetCoreSchemaHandler,
    TypeAdapter,
    ValidationError,
)
from pydantic_core import InitErrorDetails, PydanticCustomError, core_schema

from service.demonstration import (
    NOT_A_BOOLEAN,
    NOT_A_JOINT,
    DemoObject,
    Identifier,
    keys_matching,
    object_id_faults,
)
from service.domain import MODEL_ID_PATTERN

QDCLabel = Literal["touch", "near", "medium", "far"]
Units = Literal["m", "mm", "px"]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False), NOT_A_BOOLEAN]
ModelId = Annotated[
    str,
    Field(
        min_length=1,
        max_length=64,
        pattern=MODEL_ID_PATTERN,
        examples=["default"],
    ),
]
# One of the served worlds' object types (the document states them: app._world_names; a
# world's are checked against HermiT's by the tests).
ObjectType = Annotated[str, Field(min_length=1, max_length=64, examples=["bowl"])]


# What JSON Schema cannot say of a request's names (the document's enums are every served
# world's): they are the world of the model the request names, or the Advisor's.
WORLD_RULE = (
    "the model's world: every object type, action and affordance a request names is one of "
    "the world of the model it names (GET /worlds; the default model's is the first world), "
    "or of the first world for what the Advisor is asked (/advice/*, a training request's "
    "world when it names one)"
)


def _object_ids(schema: dict[str, Any]) -> None:
    """The map form's keys are object ids: an id's pattern, and not a joint name."""
    keys_matching(schema)
    schema["propertyNames"] = {**schema.get("propertyNames", {}), **NOT_A_JOINT}


_ObjectList = Annotated[
    list[DemoObject],
    Field(
        min_length=1,
        description="a demonstration's form: a list of {id, type}, the ids unique",
        examples=[[{"id": "o1", "type": "bowl"}]],
        json_schema_extra={"uniqueItems": True},
    ),
]
_ObjectMap = Annotated[
    dict[Identifier, ObjectType],
    Field(
        min_length=1,
        description="the short form: object id -> O-PrO object type",
        examples=[{"o1": "bowl"}],
        json_schema_extra=_object_ids,
    ),
]
_OBJECT_FORMS: dict[type, TypeAdapter[Any]] = {
    list: TypeAdapter(_ObjectList),
    dict: TypeAdapter(_ObjectMap),
}


class RequestObjects(dict[str, str]):
    """A request's objects, id -> type, normalised from either form they may come in: a
    demonstration's list of ``{id, type}`` (so its objects can be sent as they are) or the
    map ``{id: type}``. Every endpoint that takes objects takes this type, so both forms
    are read and refused the same way everywhere.

    ``locs`` locates each object's type in the request, relative to the field, for the
    problems about it (an unknown type), in the form the request used.
    """

    locs: tuple[tuple[str | int, ...], ...]

    @classmethod
    def __get_pydantic_core_schema__(
        cls, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        # The union gives the OpenAPI document both forms; the validation is the function's,
        # which picks the form by the input's shape, so a fault is reported at its path
        # (objects[1].id) rather than once per form under the union's labels.
        return core_schema.no_info_wrap_validator_function(
            cls._validate, handler.generate_schema(_ObjectList | _ObjectMap)
        )

    @classmethod
    def _validate(cls, value: Any, _: core_schema.ValidatorFunctionWrapHandler) -> RequestObjects:
        if isinstance(value, RequestObjects):
            return value
        form = next((f for f in _OBJECT_FORMS if isinstance(value, f)), None)
        if form is None:
            raise PydanticCustomError(
                "objects_form",
                "give the objects as a demonstration does, a list of {id, type}, or as a map "
                "id -> type",
            )
        valid = _OBJECT_FORMS[form].validate_python(value)
        if isinstance(valid, list):
            ids = [o.id for o in valid]
            out = cls((o.id, o.type) for o in valid)
            id_locs: list[tuple[str | int, ...]] = [(i, "id") for i in range(len(ids))]
            out.locs = tuple((i, "type") for i in range(len(ids)))
        else:
            ids = list(valid)
            out = cls(valid)
            id_locs = [(o,) for o in ids]
            out.locs = tuple(id_locs)
        faults = [
            InitErrorDetails(
                type=PydanticCustomError("object_id", reason),
                loc=id_locs[i],
                input=ids[i],
            )
            for i, reason in object_id_faults(ids)
        ]
        if faults:
            raise ValidationError.from_exception_data(cls.__name__, faults)
        return out


Objects = Annotated[
    RequestObjects,
    Field(
        description="the objects, in a demonstration's form (a list of {id, type}) or as a map "
        "id -> type; an id is not a joint name, a type is one the ontology knows "
        "(GET /ontology/objects)"
    ),
]


class Request(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    @classmethod
    def sent_at(cls, data: Any) -> tuple[str, ...]:
        """The field the body ``data`` stands for: () but for a body sent in a short form,
        whose faults are told at the paths the user sent."""
        return ()


class Response(BaseModel):
    model_config = ConfigDict(frozen=True)


# --------------------------------------------------------------------------------------------
# errors


class FieldError(Response):
    field: str = Field(
        description="readable path of the faulty field, e.g. "
        "body.demonstration.frames[0].joints.head[0]"
    )
    pointer: str = Field(description="RFC 6901 JSON pointer into the request body")
    reason: str
    type: str = Field(description="pydantic error type, e.g. finite_number, extra_forbidden")
    input: Any | None = Field(None, description="the offending value, when it is short")


class ProblemDetails(Response):
    """RFC 9457 problem details; every error the service returns has this shape."""

    model_config = ConfigDict(frozen=True, extra="allow")

    type: str = "about:blank"
    title: str
    status: int
    detail: str
    instance: str | None = None
    errors: list[FieldError] | None = Field(None, description="422: one entry per fault")
    known: list[str] | None = Field(None, description="404: the names that do exist")
    retry_after: int | None = Field(None, description="503: seconds to wait (as Retry-After)")
    limit: int | None = Field(None, description="413: the limit that was exceeded")

"""The Advisor of another affirl service, reached over HTTP: :class:`RemoteAdvisor`.

It needs the generated Python client, package ``affordance_irl_client`` in
``clients/python/``. That package is not on a package index, so ``pyproject.toml`` cannot
depend on it; ``make install`` installs it (``pip install --no-deps ./clients/python``), and
importing this module without it raises a ``ModuleNotFoundError`` that says so. Only a
service configured with an Advisor URL imports this module.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Mapping, Sequence
from typing import Any

import httpx
import numpy as np

try:
    from affordance_irl_client import Client as AdvisorServiceClient
    from affordance_irl_client.api.advice import (
        action_advice_advice_action_post,
        intent_advice_advice_intent_post,
        reward_advice_advice_reward_post,
        state_advice_advice_state_get,
    )
    from affordance_irl_client.api.health import ready_ready_get
    from affordance_irl_client.api.ontology import (
        object_knowledge_ontology_objects_object_type_get,
        object_types_ontology_objects_get,
    )
    from affordance_irl_client.models import (
        ActionAdviceRequest,
        DemoObject,
        DemoObjectType,
        Episode,
        EpisodeStep,
        IntentAdviceRequest,
        IntentAdviceRequestWeights,
        ProblemDetails,
        Ready,
        RewardAdviceRequest,
        SegmentSummaryIn,
        SegmentSummaryInObjects,
    )
    from affordance_irl_client.types import UNSET
except ModuleNotFoundError as exc:
    if not (exc.name or "").startswith("affordance_irl_client"):
        raise
    raise ModuleNotFoundError(
        "a remote Advisor (AFFIRL_ADVISOR_URL, --advisor-url) is called through the generated "
        "client affordance_irl_client, which is not installed: install it with "
        "`pip install --no-deps ./clients/python` from the repository (make install does)",
        name=exc.name,
    ) from exc

from irl.camdp import CAMDP
from service.domain import ActionAdvice, QDCBoundaries, SegmentSummary, StateAdvice
from service.errors import InvalidInput, NotFound, Problem, Unavailable, UnknownObjectType
from service.worlds import World, load_world


class RemoteAdvisor:
    """The Advisor of another affirl service, called over HTTP through the generated OpenAPI
    client (``affordance_irl_client``, ``clients/python/``; installed by ``make install`` or
    ``pip install --no-deps ./clients/python``, see the module).

    Every call goes through :meth:`_call`, which turns what the other service answers into
    what the in-process Advisor would raise: no answer in time or no connection -> 503, its
    own 503 -> 503 with its Retry-After, 404 -> :class:`NotFound` (an unknown object type ->
    :class:`UnknownObjectType`), 422 -> :class:`InvalidInput`, anything else -> 502."""

    def __init__(
        self,
        url: str,
        *,
        timeout: float = 60.0,
        api_key: str | None = None,
        transport: httpx.BaseTransport | None = None,
        world: World | None = None,
    ) -> None:
        self.url = url.rstrip("/")
        # the world whose names the other service's Advisor reasons with (its ontology's uses)
        self.world = world or load_world()
        self.description = f"remote {self.url}"
        headers = {"X-API-Key": api_key} if api_key else {}
        # The last response on each thread, for an answer the generated client cannot parse
        # (say a proxy's HTML 503): its status still decides the error.
        self._last = threading.local()
        httpx_args: dict[str, Any] = {"event_hooks": {"response": [self._remember]}}
        if transport is not None:
            httpx_args["transport"] = transport
        self._client = AdvisorServiceClient(
            base_url=self.url,
            headers=headers,
            timeout=httpx.Timeout(timeout),
            httpx_args=httpx_args,
        )
        self._timeout = timeout
        self._units: dict[str, StateAdvice] | None = None
        self._types: list[str] | None = None
        self._classes: dict[str, str] = {}

    def _remember(self, response: httpx.Response) -> None:
        self._last.response = response

    def start(self) -> None:
        pass  # nothing to load here; readiness is the remote service's

    def wait(self, timeout: float | None = None) -> bool:
        """Poll the remote service until its Advisor is loaded (or ``timeout`` passes)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            status = self.status()
            if status.get("ready") or status.get("state") == "failed":
                return True
            if deadline is not None and time.monotonic() > deadline:
                return False
            time.sleep(0.5)

    def _call(self, operation: Any, what: str, *args: Any, **kw: Any) -> Any:
        """Run one generated operation (``sync_detailed``); its parsed 200 answer, or the
        exception its problem+json answer stands for."""
        self._last.response = None
        try:
            response = operation.sync_detailed(*args, client=self._client, **kw)
        except httpx.TimeoutException:
            raise Unavailable(
                f"the Advisor service at {self.url} did not answer {what} "
                f"within {self._timeout:g} s",
                retry_after=5,
                title="Advisor unavailable",
            ) from None
        except httpx.HTTPError as exc:
            raise Unavailable(
                f"cannot reach the Advisor service at {self.url}: {exc}",
                retry_after=5,
                title="Advisor unavailable",
            ) from None
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            # The body does not fit the OpenAPI contract (not JSON, not a problem document,
            # an answer of another version): judge by the status alone.
            raw: httpx.Response | None = self._last.response
            if raw is None:
                raise
            raw.read()
            if raw.status_code == 200:
                raise Problem(
                    f"the Advisor service at {self.url} answered {what} with a body "
                    f"that does not fit its OpenAPI document: {exc!r}",
                    status=502,
                    title="Bad gateway",
                    slug="bad-gateway",
                ) from None
            raise self._problem(
                what, raw.status_code, raw.headers, self._json_object(raw.content), raw.text[:500]
            ) from None
        if response.status_code == 200:
            return response.parsed
        parsed = response.parsed  # None for a status the document does not list
        body = (
            parsed.to_dict()
            if isinstance(parsed, ProblemDetails)
            else self._json_object(response.content)
        )
        text = response.content.decode("utf-8", errors="replace")[:500]
        raise self._problem(what, response.status_code, response.headers, body, text)

    def _problem(
        self,
        what: str,
        status: int,
        headers: Mapping[str, str],
        problem: Mapping[str, Any],
        text: str,
    ) -> Problem:
        detail = str(problem.get("detail", text))
        where = f"the Advisor service at {self.url}"
        if status == 503:
            retry = headers.get("Retry-After")
            return Unavailable(
                f"{where}: {detail}",
                title="Advisor unavailable",
                retry_after=int(retry) if retry and retry.isdigit() else 5,
            )
        if status == 404:
            return NotFound(detail, known=problem.get("known"))
        if status == 422:
            return InvalidInput(
                f"{where} refused the request: {detail}", errors=problem.get("errors")
            )
        return Problem(
            f"{where} answered {status} to {what}: {detail}",
            status=502,
            title="Bad gateway",
            slug="bad-gateway",
        )

    @staticmethod
    def _json_object(content: bytes) -> dict[str, Any]:
        try:
            body = json.loads(content)
        except ValueError:
            return {}
        return body if isinstance(body, dict) else {}

    def status(self) -> dict[str, Any]:
        try:
            response = ready_ready_get.sync_detailed(client=self._client)
            parsed = response.parsed
            if isinstance(parsed, Ready):
                checks = parsed.checks.to_dict()
            elif isinstance(parsed, ProblemDetails):  # 503 "not ready yet", with the checks
                checks = parsed.additional_properties.get("checks", {})
            else:
                checks = json.loads(response.content).get("checks", {})
            remote = checks.get("advisor", {})
        except (httpx.HTTPError, ValueError, KeyError, TypeError, AttributeError) as exc:
            return {
                "kind": self.description,
                "ready": False,
                "state": "unreachable",
                "error": str(exc),
            }
        return {**remote, "kind": self.description, "remote_kind": remote.get("kind")}

    def state_units(self) -> dict[str, StateAdvice]:
        if self._units is None:
            data = self._call(state_advice_advice_state_get, "GET /advice/state")
            vocabulary = tuple(data.vocabulary)
            self._units = {
                unit: StateAdvice(
                    vocabulary,
                    QDCBoundaries(touch=b.touch, near=b.near, medium=b.medium, unit=b.unit),
                )
                for unit, b in data.units.additional_properties.items()
            }
        return self._units

    def state_advice(self, unit: str) -> StateAdvice:
        units = self.state_units()
        if unit not in units:
            raise ValueError(f"no QDC boundaries for unit {unit!r}; known: {sorted(units)}")
        return units[unit]

    def action_advice(
        self,
        objects: Mapping[str, str],
        summary: SegmentSummary,
        previous_action: str | None = None,
    ) -> ActionAdvice:
        body = ActionAdviceRequest(
            objects=[DemoObject(id=o, type_=DemoObjectType(t)) for o, t in objects.items()],
            summary=SegmentSummaryIn(
                start=summary.start,
                end=summary.end,
                objects=SegmentSummaryInObjects.from_dict(
                    {o: vars(v) for o, v in summary.objects.items()}
                ),
            ),
            units=UNSET,  # a summary is already abstracted
            previous_action=previous_action,
        )
        data = self._call(action_advice_advice_action_post, "POST /advice/action", body=body)
        return ActionAdvice(
            data.action_marginals.to_dict(),
            data.affordance_marginals.to_dict(),
            data.seconds,
            data.cached,
        )

    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
    ) -> np.ndarray:
        names = list(mdp.feature_names)
        steps = [
            EpisodeStep(action=int(a), features=mdp.features[int(st)].tolist())
            for st, a in first_trajectory
        ]
        if not steps:
            return np.zeros(len(names))
        body = RewardAdviceRequest(
            episode=Episode(feature_names=names, steps=steps), unsought=unsought
        )
        data = self._call(reward_advice_advice_reward_post, "POST /advice/reward", body=body)
        return np.array([data.weights[n] for n in names], dtype=float)

    def intent_advice(
        self, weights: Mapping[str, np.ndarray], criteria: Sequence[str]
    ) -> dict[str, Any]:
        body = IntentAdviceRequest(
            criteria=list(criteria),
            weights=IntentAdviceRequestWeights.from_dict(
                {i: np.asarray(w, dtype=float).tolist() for i, w in weights.items()}
            ),
        )
        return self._call(
            intent_advice_advice_intent_post, "POST /advice/intent", body=body
        ).to_dict()

    def object_types(self) -> list[str]:
        if self._types is None:
            data = self._call(object_types_ontology_objects_get, "GET /ontology/objects")
            self._types = list(data.types)
        return self._types

    def object_knowledge(self, object_type: str) -> dict[str, Any]:
        try:
            data = self._call(
                object_knowledge_ontology_objects_object_type_get,
                f"GET /ontology/objects/{object_type}",
                object_type,
            )
        except NotFound as exc:
            raise UnknownObjectType(object_type, exc.extensions.get("known") or []) from None
        return data.to_dict()

    def object_use(self, object_type: str) -> str:
        # the ontology is fixed for the Advisor service's lifetime: ask once per type
        if object_type not in self._classes:
            knowledge = self.object_knowledge(object_type)
            self._classes[object_type] = self.world.use_of(knowledge["affordances"])
        return self._classes[object_type]

    def with_networks(self, networks: Mapping[str, str]) -> RemoteAdvisor:
        raise Unavailable(
            "this model carries its own MLNs (affirl train --learn-mln), which only an Advisor "
            "in this process can use; this service's Advisor is another service's "
            f"({self.description}): serve the model without AFFIRL_ADVISOR_URL",
            retry_after=None,
            title="Model needs an in-process Advisor",
        )

    def close(self) -> None:
        self._client.get_httpx_client().close()

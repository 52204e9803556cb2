"""Choosing the store, without a database: AFFIRL_STORE takes PostgreSQL URLs only, naming
the variable otherwise; a replica is named <host>:<port> unless AFFIRL_REPLICA says; a
database that cannot be reached stops the store at once with the reason, which the HTTP
layer words as a 503 with Retry-After."""

from __future__ import annotations

import socket
import time

import pytest

from service.api.problems import store_problem
from service.api.settings import Settings
from service.bench.serving import free_port
from service.errors import StoreUnavailable
from service.store import StreamLimits
from service.store.postgres import PostgresStore


def test_the_store_setting_takes_postgresql_urls_only() -> None:
    url = "postgresql://affirl@db.lab:5432/affirl"
    assert Settings.from_env({"AFFIRL_STORE": url}).store == url
    assert Settings.from_env({"AFFIRL_STORE": ""}).store is None  # the folder, as before
    with pytest.raises(ValueError, match="AFFIRL_STORE.*not a PostgreSQL URL"):
        Settings.from_env({"AFFIRL_STORE": "mysql://db.lab/affirl"})
    assert Settings.from_env({"AFFIRL_PORT": "9001"}).replica_name == f"{socket.gethostname()}:9001"
    assert Settings.from_env({"AFFIRL_REPLICA": "left"}).replica_name == "left"
    with pytest.raises(ValueError, match="AFFIRL_JOB_LEASE"):
        Settings.from_env({"AFFIRL_JOB_LEASE": "0"})


def test_an_unreachable_database_is_a_store_error_worded_as_a_503() -> None:
    began = time.monotonic()
    with pytest.raises(StoreUnavailable) as refused:
        PostgresStore(
            f"postgresql://affirl@127.0.0.1:{free_port()}/affirl",  # nothing listens there
            limits=StreamLimits(1, 1.0),
            replica="r",
        )
    assert time.monotonic() - began < 5
    assert refused.value.what == "opening the store"
    assert "refused" in refused.value.reason  # libpq's words
    problem = store_problem(refused.value)
    assert problem.status == 503 and problem.headers == {"Retry-After": "1"}
    assert "unreachable" in problem.detail and "send the request again" in problem.detail

"""The PostgreSQL store (service.store.postgres) against a real PostgreSQL, without HTTP: each
store object here stands for one replica. The schema is migrated once however many replicas
start at once, and a newer one is refused; of replicas claiming jobs at once each job goes to
one, and a lapsed lease goes to another replica that then writes the record alone; a model
stored through one replica is served by another, replaced by version, and refused when its
document does not match the manifest; a stream's chunks taken by one replica are read by
another, a failed block leaves none, and the limits count every replica's streams."""

from __future__ import annotations

import itertools
import threading
import time
import uuid
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import psycopg
import pytest

from service.bench.postgres import LocalPostgres, binaries
from service.errors import StoreError, TooManyStreams
from service.store import Job, StreamLimits
from service.store.postgres import PostgresStore

pytestmark = [
    pytest.mark.server,  # starts a PostgreSQL server process
    pytest.mark.skipif(
        binaries() is None,
        reason="no PostgreSQL server binaries (initdb, pg_ctl): apt-get install postgresql, "
        "or set AFFIRL_PG_BIN",
    ),
]

LIMITS = StreamLimits(max_streams=3, idle=60, per_client=2)
_names = itertools.count()


@dataclass
class Model:
    """What the store asks of a model: its id and its document."""

    id: str
    data: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"id": self.id, **self.data}


def load(document: dict[str, Any]) -> Any:
    return Model(document.pop("id"), document)


@pytest.fixture(scope="module")
def server() -> Iterator[LocalPostgres]:
    with LocalPostgres() as pg:
        yield pg


@pytest.fixture
def url(server: LocalPostgres) -> str:
    """A new, empty database for each test."""
    name = f"t{next(_names)}"
    with psycopg.connect(server.url, autocommit=True) as conn:
        conn.execute(f"CREATE DATABASE {name}")
    return server.url.rsplit("/", 1)[0] + f"/{name}"


def replica(url: str, name: str = "r", lease: float = 15.0) -> PostgresStore:
    return PostgresStore(url, limits=LIMITS, replica=name, lease=lease, loader=load)


def test_replicas_starting_at_once_migrate_once_and_a_newer_schema_is_refused(url) -> None:
    stores: list[PostgresStore] = []
    threads = [
        threading.Thread(target=lambda i=i: stores.append(replica(url, f"r{i}"))) for i in range(4)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(stores) == 4
    with psycopg.connect(url) as conn:
        assert conn.execute("SELECT version FROM affirl_migrations").fetchall() == [(1,)]
        conn.execute("INSERT INTO affirl_migrations (version, name) VALUES (99, 'future')")
    with pytest.raises(StoreError, match="version 99, newer than this service knows"):
        replica(url)
    for store in stores:
        store.close()


def test_each_job_is_claimed_by_one_replica_and_a_lapsed_lease_by_another(url) -> None:
    stores = [replica(url, f"r{i}") for i in range(4)]
    queued = {uuid.uuid4().hex for _ in range(20)}
    for job_id in queued:
        stores[0].jobs.submit(Job(job_id, "m"), {"n": job_id})
    claims: list[tuple[str, str]] = []

    def claim_all(store: PostgresStore) -> None:
        while (claimed := store.jobs.claim()) is not None:
            assert claimed.spec == {"n": claimed.job.id}
            claims.append((claimed.job.id, store.jobs.replica))

    threads = [threading.Thread(target=claim_all, args=(s,)) for s in stores]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(j for j, _ in claims) == sorted(queued)  # each once
    # a job another replica is claiming (its row locked) is skipped, not waited for
    stores[0].jobs.submit(Job("locked", "m"), {})
    with psycopg.connect(url) as conn, conn.transaction():
        conn.execute("SELECT * FROM affirl_jobs WHERE id = 'locked' FOR UPDATE")
        began = time.monotonic()
        assert stores[1].jobs.claim() is None
        assert time.monotonic() - began < 1
    assert stores[1].jobs.claim() is not None
    for store in stores:
        store.close()

    first, second = replica(url, "first", lease=0.5), replica(url, "second", lease=5)
    first.jobs.submit(Job("lapsing", "m"), {})
    held = first.jobs.claim()
    assert held is not None and held.job.attempts == 1
    assert second.jobs.claim() is None  # held: nothing to take
    time.sleep(0.7)  # the first replica stops renewing (as if killed)
    taken = second.jobs.claim()
    assert taken is not None and taken.job.id == "lapsing" and taken.job.attempts == 2
    assert not first.jobs.renew(held.job)
    held.job.progress.append("from the replica that lost it")
    first.jobs.save(held.job)  # not written: the job is the second replica's now
    record = second.jobs.load("lapsing")
    assert record is not None and record.replica == "second" and record.progress == []
    taken.job.state = "succeeded"
    second.jobs.save(taken.job)
    assert first.jobs.load("lapsing").state == "succeeded"  # type: ignore[union-attr]
    assert first.jobs.states() == {"succeeded": 1, "running": 21}
    first.close()
    second.close()


def test_a_model_stored_through_one_replica_is_served_by_another(url) -> None:
    one, other = replica(url, "one"), replica(url, "other")
    entry = one.models.save(Model("m", {"w": [1, 2]}))  # type: ignore[arg-type]
    assert entry.file == "m.v1" and other.models.ids() == ["m"]
    assert other.models.get("m") == Model("m", {"w": [1, 2]})
    assert other.models.save(Model("m", {"w": [3]})).file == "m.v2"  # type: ignore[arg-type]
    assert one.models.get("m") == Model("m", {"w": [3]})
    with psycopg.connect(url) as conn:  # one version kept; then a document tampered with
        assert conn.execute("SELECT version FROM affirl_model_versions").fetchall() == [(2,)]
        conn.execute('UPDATE affirl_model_versions SET document = \'{"id": "m"}\'')
    fresh = replica(url, "fresh")
    assert fresh.models.get("m") is None
    assert "does not match the manifest's checksum" in (fresh.models.error("m") or "")
    assert one.models.delete("m") and not other.models.delete("m")
    assert fresh.models.listing() == [] and one.models.ids() == []
    for store in (one, other, fresh):
        store.close()


def test_a_streams_chunks_are_read_by_another_replica_and_a_failed_block_leaves_none(
    url,
) -> None:
    one, other = replica(url, "one"), replica(url, "other")
    stream = one.streams.open({"follows": "x"}, client="robot")
    with one.streams.stream(stream) as entry:
        assert entry.unseen() == [] and entry.meta == {"follows": "x"}
        with entry.appending(b'{"n": 1}'):
            pass
    with pytest.raises(RuntimeError), other.streams.stream(stream) as entry:
        assert entry.unseen() == [b'{"n": 1}']
        with entry.appending(b'{"n": 2}'):
            raise RuntimeError("the follower could not take it")
    with other.streams.stream(stream) as entry:  # forgotten, so read from the start again
        assert entry.unseen() == [b'{"n": 1}']
        with entry.appending(b'{"n": 2}'):
            pass
    with one.streams.stream(stream) as entry:
        assert entry.unseen() == [b'{"n": 2}']
    assert one.streams.count() == other.streams.count() == 1

    other.streams.open({}, client="robot")  # the client's second, on the other replica
    with pytest.raises(TooManyStreams) as refused:
        one.streams.open({}, client="robot")
    assert refused.value.per_client and refused.value.limit == 2
    one.streams.open({}, client="another")
    with pytest.raises(TooManyStreams):
        other.streams.open({}, client="a third")
    one.streams.close(stream)
    assert other.streams.count() == 2
    one.close()
    other.close()

"""A real PostgreSQL server in a temporary folder, on a free loopback port, for the
PostgreSQL store's tests and ``affirl bench --only replicas``: Debian's binaries
(``/usr/lib/postgresql/*/bin``, or ``$AFFIRL_PG_BIN``, or ``initdb`` on PATH) run by
``initdb`` and ``pg_ctl``; as root, as the ``postgres`` user (``initdb`` refuses root)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from service.bench.serving import free_port

__all__ = ["LocalPostgres", "binaries"]


def binaries() -> Path | None:
    """The folder of ``initdb`` and ``pg_ctl`` (None when there is none)."""
    if os.environ.get("AFFIRL_PG_BIN"):
        return Path(os.environ["AFFIRL_PG_BIN"])
    found = sorted(Path("/usr/lib/postgresql").glob("*/bin/initdb"), key=lambda p: int(p.parts[-3]))
    if found:
        return found[-1].parent
    initdb = shutil.which("initdb")
    return Path(initdb).parent if initdb else None


class LocalPostgres:
    """``initdb`` in a new temporary folder, then :meth:`start`/:meth:`stop` as often as a
    test wants (the data stays until :meth:`remove`); :attr:`url` to connect to it."""

    def __init__(self) -> None:
        folder = binaries()
        if folder is None:
            raise RuntimeError(
                "no PostgreSQL server binaries (initdb, pg_ctl): apt-get install postgresql"
            )
        self.bin = folder
        # not under pytest's tmp_path: as root, the postgres user must be able to enter it
        self.root = Path(tempfile.mkdtemp(prefix="affirl-pg-"))
        self.data = self.root / "data"
        self.port = free_port()
        self.url = f"postgresql://affirl@127.0.0.1:{self.port}/affirl"
        self._as: list[str] = []
        if os.geteuid() == 0:
            self._as = ["runuser", "-u", "postgres", "--"]
            shutil.chown(self.root, "postgres")
        self._run(
            "initdb", "-D", self.data, "-U", "affirl", "--auth=trust", "-E", "UTF8", "--no-sync"
        )
        conf = self.data / "postgresql.conf"
        with conf.open("a") as out:
            out.write(
                f"listen_addresses = '127.0.0.1'\nport = {self.port}\n"
                f"unix_socket_directories = '{self.root}'\nfsync = off\n"
                "max_connections = 200\n"
            )
        self.start()
        self._run("createdb", "-h", "127.0.0.1", "-p", str(self.port), "-U", "affirl", "affirl")

    def _run(self, tool: str, *args: str | Path) -> None:
        done = subprocess.run(
            [*self._as, str(self.bin / tool), *map(str, args)],
            capture_output=True,
            text=True,
            timeout=120,
            cwd=self.root,
        )
        if done.returncode != 0:
            raise RuntimeError(f"{tool} failed ({done.returncode}): {done.stderr or done.stdout}")

    def start(self) -> None:
        self._run("pg_ctl", "-D", self.data, "-l", self.root / "server.log", "-w", "start")

    def stop(self) -> None:
        """A fast shutdown: open connections are cut, as when the server goes away."""
        self._run("pg_ctl", "-D", self.data, "-m", "fast", "-w", "stop")

    def remove(self) -> None:
        if (self.data / "postmaster.pid").exists():
            self.stop()
        shutil.rmtree(self.root, ignore_errors=True)

    def __enter__(self) -> LocalPostgres:
        return self

    def __exit__(self, *exc: object) -> None:
        self.remove()

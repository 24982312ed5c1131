"""Claims: bound duplicate work when several runs share a store.

Before computing an execution key ``k`` a worker creates ``keys/<k[:2]>/<k>.claim`` (its
host, pid, a random token and a timestamp). Locally the create is atomic (``O_CREAT |
O_EXCL``), so one process wins; on object stores fsspec has no portable exclusive create,
and the claim is best effort (write, read back, keep it only if the token is ours). A
worker that finds a fresh claim polls for the key record and serves it as a cache hit; a
claim whose timestamp is older than the lease, or whose holder is a dead process on this
host, is stale and taken over. The holder refreshes the timestamp every third of the lease
while it computes and removes the claim after writing the key record (or failing).

Claims only avoid duplicate work; correctness never depends on them: artifacts are
content-addressed and published atomically, so two processes computing one key write the
same bytes and either copy is valid.
"""
from __future__ import annotations

import logging
import os
import socket
import threading
import time
import uuid
from collections.abc import Callable
from typing import Any

from .gc import entry_mtime
from .hashing import canonical_json
from .store import Store

#: Seconds without a heartbeat after which a claim is stale (0 disables claims).
LEASE_S = 60.0
HOST = socket.gethostname()


def claim_path(store: Store, key: str) -> str:
    return store.path("keys", key[:2], f"{key}.claim")


def holder(store: Store, path: str) -> dict[str, Any] | None:
    """The claim at *path* (``time`` at least), or None when there is none."""
    info = store.read_json(path)
    if isinstance(info, dict) and isinstance(info.get("time"), int | float):
        return info
    try:  # being written, or torn by a crash: its age is the file's
        return {"time": entry_mtime(store.fs.info(path))}
    except FileNotFoundError:
        return None


def is_stale(info: dict[str, Any], lease_s: float, now: float | None = None) -> bool:
    """True when the claim's heartbeat is older than *lease_s* or its holder died on this host."""
    if (now if now is not None else time.time()) - float(info["time"]) > lease_s:
        return True
    if info.get("host") != HOST or not isinstance(info.get("pid"), int):
        return False
    try:
        os.kill(info["pid"], 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


class Claim:
    """A held claim, refreshed by the process's heartbeat thread until :meth:`release`."""

    def __init__(self, store: Store, path: str, token: str, lease_s: float) -> None:
        self.store, self.path, self.token, self.lease_s = store, path, token, lease_s
        self.beaten = time.time()
        self.released = False
        self._lock = threading.Lock()  # a beat never re-creates a released claim

    def payload(self) -> bytes:
        return canonical_json({"token": self.token, "host": HOST, "pid": os.getpid(), "time": time.time()})

    def create(self) -> bool:
        """Create the claim file; False if another claim exists (or won the best-effort race)."""
        data = self.payload()
        if self.store.is_local:
            os.makedirs(os.path.dirname(self.path), exist_ok=True)
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                return False
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
            return True
        if self.store.fs.exists(self.path):
            return False
        self.store.fs.pipe_file(self.path, data)
        return self.ours()

    def ours(self) -> bool:
        return (self.store.read_json(self.path) or {}).get("token") == self.token

    def beat(self) -> None:
        """Refresh the timestamp (if the claim is still ours)."""
        with self._lock:
            self.beaten = time.time()
            if not self.released and self.ours():
                self.store.write_bytes(self.path, self.payload())

    def start_heartbeat(self) -> None:
        global _BEAT
        with _LOCK:
            _HELD[self.token] = self
            if _BEAT is None or not _BEAT.is_alive():
                _BEAT = threading.Thread(target=_heartbeat, name="s2s-claims", daemon=True)
                _BEAT.start()
        _WAKE.set()

    def release(self) -> None:
        with _LOCK:
            _HELD.pop(self.token, None)
        with self._lock:
            self.released = True
            if self.ours():
                self.store.remove(self.path)


_HELD: dict[str, Claim] = {}  # token -> claim held by this process
_LOCK = threading.Lock()
_WAKE = threading.Event()
_BEAT: threading.Thread | None = None


def _heartbeat() -> None:
    """One thread per process refreshes every held claim each third of its lease."""
    while True:
        _WAKE.clear()  # before the snapshot: a claim started after it wakes the wait below
        with _LOCK:
            held = list(_HELD.values())
        now = time.time()
        for claim in held:
            if now - claim.beaten >= claim.lease_s / 3:
                try:
                    claim.beat()
                except Exception as exc:  # noqa: BLE001 - a missed beat only risks a takeover (duplicate work)
                    logging.getLogger(__name__).warning("claim %s: heartbeat failed: %s", claim.path, exc)
        due = [claim.beaten + claim.lease_s / 3 - time.time() for claim in held]
        _WAKE.wait(max(0.01, min(due)) if due else None)


def claim_or_wait(
    store: Store, key: str, check: Callable[[], dict[str, str] | None], *, lease_s: float = LEASE_S,
) -> tuple[Claim | None, dict[str, str] | None]:
    """Claim *key* for computing, or wait until whoever holds it has published.

    Parameters
    ----------
    store : Store
        Where the claim and the key record live.
    key : str
        The execution key about to be computed.
    check : callable
        Returns the key's valid cached outputs, or None (:func:`~s2s_graph.graph.lookup`).
    lease_s : float
        Seconds without a heartbeat after which another worker's claim is taken over.

    Returns
    -------
    (Claim or None, dict or None)
        ``(claim, None)``: the caller computes, then calls ``claim.release()``;
        ``(None, outputs)``: another process published the result meanwhile.
    """
    path = claim_path(store, key)
    delay = 0.01
    while True:
        claim = Claim(store, path, uuid.uuid4().hex, lease_s)
        if claim.create():
            try:
                outputs = check()  # the holder we waited for may have published just before we claimed
            except BaseException:
                claim.release()
                raise
            if outputs is not None:
                claim.release()
                return None, outputs
            claim.start_heartbeat()
            return claim, None
        info = holder(store, path)
        if info is None:
            continue  # released meanwhile: claim it (or find its result) on the next pass
        if is_stale(info, lease_s):
            if holder(store, path) == info:  # still the stale claim we judged, not a new taker's
                store.remove(path)
            continue
        outputs = check()
        if outputs is not None:
            return None, outputs
        time.sleep(delay)
        delay = min(2 * delay, 0.5)

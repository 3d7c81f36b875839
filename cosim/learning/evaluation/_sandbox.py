"""Entry point of a sandbox process (see :class:`cosim.learning.evaluation.worker.Sandbox`).

Reads length-prefixed pickles from stdin, answers on a private copy of stdout (the real
stdout is pointed at stderr, so prints of tasks and libraries never corrupt the channel) and
exits when its parent is gone.
"""

from __future__ import annotations

import os
import pickle
import struct
import sys
import threading
import time

_HEADER = struct.Struct("<Q")


def _watch_parent(parent: int) -> None:
    while True:
        if os.getppid() != parent:
            os._exit(0)
        time.sleep(0.5)


def _read(stream, n: int) -> bytes:
    data = b""
    while len(data) < n:
        chunk = stream.read(n - len(data))
        if not chunk:
            raise EOFError
        data += chunk
    return data


def main() -> None:
    """Serve ``("init",)`` and ``("eval", pickled task, candidate)`` requests until EOF."""
    channel = os.fdopen(os.dup(1), "wb", buffering=0)
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    threading.Thread(target=_watch_parent, args=(os.getppid(),), daemon=True).start()
    inp = sys.stdin.buffer

    def reply(obj) -> None:
        data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
        channel.write(_HEADER.pack(len(data)) + data)

    while True:
        try:
            n = _HEADER.unpack(_read(inp, _HEADER.size))[0]
            raw = _read(inp, n)
        except EOFError:
            return
        from .records import EvaluationRecord
        from .worker import evaluate_inline

        msg = pickle.loads(raw)
        if msg[0] == "init":
            reply("ready")
            continue
        _, task_bytes, candidate = msg
        try:
            task = pickle.loads(task_bytes)
        except Exception as exc:  # e.g. a task class this machine cannot import
            reply(EvaluationRecord.failed(candidate, f"error: cannot load the task: {exc!r}"))
            continue
        reply(evaluate_inline(task, candidate))


if __name__ == "__main__":
    main()

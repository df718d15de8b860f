"""``coning batch`` in several processes: the requests of the core commands are answered by worker processes
forked from this one, in parallel, and the answers written in the order of the input (docs/json.md, batch).

The core commands (table, stability, twist, jump, drift) only read: their requests may run in any order and
in any process, and each answer is still the document the command prints alone (each worker runs
``batch_line.run_line``, as one process does). Any other line (another command, which may write a file; a line
that is no request) runs here, in this process, once every line before it has been answered, and the lines
after it wait for it: what a request writes is there for the lines after it, as in one process.
``--stop-on-error`` stops at the first failed answer in the input's order; answers computed after it are
dropped (they only read).

A request seen before goes to the worker that answered it, so it is answered from that worker's memo; a new
one to the worker with the fewest requests unanswered. Workers are forked when first needed; each reads its requests from a pipe and writes its
answers to another, one JSON line each, and ends (``os._exit``) when its pipe closes. Standard input is read
here as it comes (a client may wait for an answer before it writes its next line); at most ``IN_FLIGHT`` lines
are held unanswered, so a long input is not read ahead of its answers.
"""

from __future__ import annotations

import collections
import json
import os
import selectors
import signal
import sys

from ..errors import IOFailure
from .batch_line import BAD_REQUEST, INTERNAL, INTERRUPTED, MAX_DEPTH, READ_SIZE, Lines, _dumps, _error, run_line

IN_FLIGHT = 256  # lines read and not yet answered, at most
HOMES = 4096  # command lines whose worker is remembered (the oldest goes first)
MAX_JOBS = 64


def default_jobs() -> int:
    """The processors this process may run on, at most 4 (each worker keeps a memo of its own)."""
    try:
        cpus = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cpus = os.cpu_count() or 1
    return max(1, min(cpus, 4))


def usable() -> bool:
    """Whether requests can go to worker processes: this system forks, and standard input and output are the
    process's own descriptors (not streams an in-process caller put there, not closed)."""
    if not hasattr(os, "fork"):
        return False
    try:  # io.UnsupportedOperation is an OSError and a ValueError
        return sys.stdin.fileno() == 0 and sys.stdout.fileno() == 1
    except (AttributeError, ValueError, OSError):
        return False


def _core_args(line: str, core: tuple[str, ...]) -> list[str] | None:
    """The command line of a request of a core command, else None (the line runs in this process)."""
    if line.count("[") + line.count("{") > MAX_DEPTH:
        return None
    try:
        request = json.loads(line)
    except (ValueError, RecursionError):
        return None
    if type(request) is not dict or set(request) - {"id", "args"}:
        return None
    args = request.get("args")
    if type(args) is not list or not args or not all(type(a) is str for a in args) or args[0] not in core:
        return None
    return args


class _Entry:
    """A line read and not yet written out: its answer (text, exit status, notes) once known."""

    __slots__ = ("number", "line", "args", "answer", "sent")

    def __init__(self, number: int, line: str | None, args: list[str] | None, answer=None):
        self.number, self.line, self.args, self.answer, self.sent = number, line, args, answer, False

    @property
    def here(self) -> bool:
        """Run in this process, at the head of the input (another command's request, a line that is none)."""
        return self.args is None and self.answer is None


class _Worker:
    def __init__(self, index: int, others: list[int]):
        """``others``: the batch's ends of the other workers' pipes, which this one must not hold open (a worker
        ends when its requests pipe closes: a copy held by another would keep it open)."""
        self.index = index
        requests_r, self.requests = os.pipe()
        self.answers, answers_w = os.pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        try:
            self.pid = os.fork()
        except OSError:  # no process to be had (a limit on processes, memory): the caller answers the line
            for fd in (requests_r, self.requests, self.answers, answers_w):
                os.close(fd)
            raise
        if self.pid == 0:  # the worker: never returns
            for fd in (self.requests, self.answers, *others):
                os.close(fd)
            _serve(requests_r, answers_w)
        os.close(requests_r)
        os.close(answers_w)
        os.set_blocking(self.requests, False)
        os.set_blocking(self.answers, False)
        self.to_send = bytearray()
        self.received = bytearray()
        self.waiting: set[int] = set()  # line numbers sent and not answered

    def close(self, kill: bool) -> None:
        """Close the batch's ends of the pipes (the worker then ends); ``kill`` it if it has lines to answer."""
        for fd in (self.requests, self.answers):
            try:
                os.close(fd)
            except OSError:
                pass
        if kill:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except OSError:
                pass

    def reap(self) -> None:
        try:
            os.waitpid(self.pid, 0)
        except OSError:
            pass


def _serve(requests_fd: int, answers_fd: int) -> None:
    """A worker's loop: [line number, line] in, [line number, answer text, exit status, notes] out."""
    code = 0
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the batch's to handle
        devnull = os.open(os.devnull, os.O_RDONLY)
        os.dup2(devnull, 0)  # the batch's input is not a worker's to read
        os.close(devnull)
        with os.fdopen(requests_fd, "rb") as requests, os.fdopen(answers_fd, "wb") as answers:
            for raw in requests:
                number, line = json.loads(raw)
                doc, exit_code, notes = run_line(line, number)
                answers.write((json.dumps([number, _dumps(doc, number), exit_code, notes]) + "\n").encode())
                answers.flush()
    except BaseException:  # the batch went away (a broken pipe), or a bug: the batch reports its lines unanswered
        code = 1
    finally:
        os._exit(code)  # no exit handlers, and no flush of the buffers this process inherited


class _Pool:
    """The batch's side: standard input in, requests out to the workers, answers back, answers out in order."""

    def __init__(self, jobs: int, core: tuple[str, ...]):
        self.jobs, self.core = jobs, core
        self.workers: list[_Worker | None] = [None] * jobs
        # poll, not epoll: standard input may be a regular file, which epoll refuses (and poll finds ready)
        self.selector = getattr(selectors, "PollSelector", selectors.SelectSelector)()
        self.lines = Lines()
        self.queue: collections.deque[_Entry] = collections.deque()
        self.by_number: dict[int, _Entry] = {}
        self.home: dict[tuple[str, ...], int] = {}  # a request's command line -> the worker that answered it
        self.barriers = 0  # lines in the queue to run here, not yet run: the core requests after them wait
        self.stdin_fd = sys.stdin.fileno()
        self.stdin_open = True
        self.reading = False

    # --- the lines read ---
    def take(self, number: int, item) -> None:
        if isinstance(item, tuple):
            doc = _error(None, BAD_REQUEST, f"line {number}: {item[0]}", 2, number)
            entry = _Entry(number, None, None, (_dumps(doc, number), 2, ""))
        elif not item.strip():
            return
        else:
            entry = _Entry(number, item, _core_args(item, self.core))
            if entry.here:
                self.barriers += 1
            elif not self.barriers:
                self.dispatch(entry)
        self.queue.append(entry)
        self.by_number[number] = entry

    def dispatch(self, entry: _Entry) -> None:
        key = tuple(entry.args)
        k = self.home.get(key)
        if k is None:  # a request not seen before: to the worker with the fewest unanswered
            k = min(range(self.jobs), key=lambda i: len(self.workers[i].waiting) if self.workers[i] else 0)
            if len(self.home) >= HOMES:
                self.home.pop(next(iter(self.home)))
            self.home[key] = k
        w = self.workers[k]
        if w is None:
            others = [fd for o in self.workers if o is not None for fd in (o.requests, o.answers)]
            try:
                w = self.workers[k] = _Worker(k, others)
            except OSError:  # no worker could be forked: this process answers the request, as one process does
                doc, exit_code, notes = run_line(entry.line, entry.number)
                entry.answer, entry.sent = (_dumps(doc, entry.number), exit_code, notes), True
                return
            self.selector.register(w.answers, selectors.EVENT_READ, ("answers", k))
        w.to_send += (json.dumps([entry.number, entry.line]) + "\n").encode()
        w.waiting.add(entry.number)
        entry.sent = True
        self.send(w)

    def send(self, w: _Worker) -> None:
        try:
            sent = os.write(w.requests, w.to_send)
        except BlockingIOError:
            sent = 0
        except OSError:  # the worker has gone: its lines are answered when its answers pipe ends
            w.to_send.clear()
            sent = 0
        del w.to_send[:sent]
        watched = w.requests in self.selector.get_map()
        if w.to_send and not watched:
            self.selector.register(w.requests, selectors.EVENT_WRITE, ("room", w.index))
        elif not w.to_send and watched:
            self.selector.unregister(w.requests)

    def received(self, k: int) -> None:
        w = self.workers[k]
        try:
            data = os.read(w.answers, READ_SIZE)
        except BlockingIOError:
            return
        except OSError:
            data = b""
        if not data:  # the worker ended: a line it did not answer is a bug in coning
            self.selector.unregister(w.answers)
            if w.requests in self.selector.get_map():
                self.selector.unregister(w.requests)
            w.close(kill=False)
            w.reap()
            self.workers[k] = None
            for number in w.waiting:
                doc = _error(None, INTERNAL, f"line {number}: the worker process answering it ended", 1, number)
                self.by_number[number].answer = (_dumps(doc, number), 1, "")
            return
        w.received += data
        while True:
            at = w.received.find(b"\n")
            if at < 0:
                return
            number, text, exit_code, notes = json.loads(bytes(w.received[:at]))
            del w.received[: at + 1]
            w.waiting.discard(number)
            self.by_number[number].answer = (text, exit_code, notes)

    # --- the answers written ---
    def ready(self):
        """The answers at the head of the input, in order: a line to run here runs when it is at the head,
        and the core requests that waited for it are sent."""
        while self.queue and (self.queue[0].answer is not None or self.queue[0].here):
            entry = self.queue.popleft()
            del self.by_number[entry.number]
            if entry.answer is None:
                doc, exit_code, notes = run_line(entry.line, entry.number)
                entry.answer = (_dumps(doc, entry.number), exit_code, notes)
                self.barriers -= 1
                for later in self.queue:
                    if later.here:
                        break
                    if later.args is not None and not later.sent:
                        self.dispatch(later)
            yield entry.answer

    def wait(self) -> None:
        """Read what standard input and the workers have (blocking until something comes)."""
        want = self.stdin_open and len(self.queue) < IN_FLIGHT
        if want != self.reading:
            if want:
                self.selector.register(self.stdin_fd, selectors.EVENT_READ, ("stdin", None))
            else:
                self.selector.unregister(self.stdin_fd)
            self.reading = want
        for key, _ in self.selector.select():
            kind, k = key.data
            if kind == "stdin":
                try:
                    data = os.read(self.stdin_fd, READ_SIZE)
                except OSError as exc:
                    raise IOFailure(f"cannot read standard input: {exc.strerror or exc}") from None
                if not data:
                    self.stdin_open = False
                    self.selector.unregister(self.stdin_fd)
                    self.reading = False
                for number, item in self.lines.feed(data, end=not data):
                    self.take(number, item)
            elif kind == "answers":
                if self.workers[k] is not None:
                    self.received(k)
            elif self.workers[k] is not None:  # "room": the worker's requests pipe can take more
                self.send(self.workers[k])

    def close(self) -> None:
        running = [w for w in self.workers if w is not None]
        for w in running:
            w.close(kill=bool(w.waiting))
        for w in running:
            w.reap()
        self.selector.close()


def serve(keep_going: bool, jobs: int, forward_notes: bool, core: tuple[str, ...]) -> int:
    """Answer standard input's requests with up to ``jobs`` worker processes; the worst exit status."""
    pool = _Pool(jobs, core)
    worst = 0
    try:
        while True:
            for text, exit_code, notes in pool.ready():
                if notes and forward_notes:
                    sys.stderr.write(notes)
                sys.stdout.write(text + "\n")
                sys.stdout.flush()
                worst = max(worst, exit_code)
                if exit_code == INTERRUPTED or (exit_code and not keep_going):
                    return worst
            if not pool.stdin_open and not pool.queue:
                return worst
            pool.wait()
    finally:
        pool.close()

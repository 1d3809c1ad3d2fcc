"""The session's background runs as the pages show them: a run outlives a visit to another page.

A page's background callback writes into stores of the app's shell (``app.py`` places them),
never into the page itself: Dash drops the result of a callback whose outputs leave the layout,
so a run written into its page was lost when the user opened another one, while its progress bar,
found again by id on return, climbed to the end beside controls reset to their defaults. In the
shell the outputs never leave, Dash's own poll of the job goes on on every page, and the page
shows the run again when it is back, with the question the run answers.

Each kind of run (:data:`JOBS`) has these stores, JSON only:

- ``request``: the question of a Run click, ``{"run", "question"}``, written by a plain callback
  of the page, which checks the question first; the background callback takes it as its Input.
  (A background callback whose Input were the page's Run button would fire whenever the page
  is opened again: Dash calls a callback whose inputs enter the layout without its outputs.)
  :func:`view` reads it too, to tell the asked run's progress from an earlier run's still in the
  store (that one's Cancel would end nothing).
  Memory storage: an empty session store sets its data to null as the app loads, which would
  start every kind of run, on every page, at once;
- ``progress``: the job's ``set_progress`` ``{"run", "question", "done", "total", "label"}``;
  or ``{"notice": message}`` when the job failed or was refused (``on_error``), with
  ``"waiting": true`` when it was refused because another run of the session was going: that
  notice is cleared when any run of the session ends (:func:`refuse`), so "You already have a
  job ..." does not stay on screen after the job it waited for is over;
- ``running``: Dash's ``running`` output, True while the job runs; memory storage, so it is
  None after a reload (no poll is left to end the run);
- ``outcome``: the finished run, ``{"run", "question", "status"}``;
- ``result``: its document (large: the pages read it as State);

``result`` and then ``outcome`` are written with ``set_props`` at the end of the job, which has no
Outputs: Dash holds back every callback whose Input is an Output of a callback still running, so
a page reading them as Inputs would not see the progress until the end.

and a ``cancelled`` store: the run whose Cancel was clicked. :func:`view` reads them into what
the page shows.

The background callback's one Output is an ``ended`` store (the run's id when the job ends),
read by no callback. It must be an Output of its own: Dash's renderer ends a running job
("oldJob") when another background callback starts whose Outputs are the same, and with no
Outputs every run's were the same (none), so a Tab. 2 clicked while the sweep ran ended the
sweep (and its job-book record with it) instead of being told to wait.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from dash import ALL, Input, Output, State, callback, clientside_callback, dcc, html, set_props
from dash.exceptions import PreventUpdate

from background import REFUSALS, job_message

#: The background runs of the pages: the catalogue, Tab. 2 again, a custom sweep, /synthesis's search
#: for a smaller strut.
JOBS = ("catalogue", "table2", "sweep", "synthesis_search")

_PARTS = {"request": "memory", "progress": "session", "running": "memory", "outcome": "session", "result": "session",
          "cancelled": "session", "ended": "memory"}


@dataclass(frozen=True)
class Job:
    """The shell stores of one kind of run (``Job("sweep").progress`` is a component id)."""

    name: str

    def _id(self, part: str) -> dict:
        return {"type": "inerterlab-job", "job": self.name, "part": part}

    @property
    def request(self) -> dict:
        return self._id("request")

    @property
    def progress(self) -> dict:
        return self._id("progress")

    @property
    def running(self) -> dict:
        return self._id("running")

    @property
    def outcome(self) -> dict:
        return self._id("outcome")

    @property
    def result(self) -> dict:
        return self._id("result")

    @property
    def cancelled(self) -> dict:
        return self._id("cancelled")

    @property
    def ended(self) -> dict:
        return self._id("ended")

    def watched(self, kind=Input) -> list:
        """The dependencies :func:`view` reads, in its order: ``kind`` (``Input``, the default, or
        ``State``) of the progress, running, outcome, cancelled and request stores."""
        return [kind(self.progress, "data"), kind(self.running, "data"), kind(self.outcome, "data"),
                kind(self.cancelled, "data"), kind(self.request, "data")]


def shell_stores() -> list[dcc.Store]:
    """The stores of every run, for the app's shell (they must never leave the layout)."""
    return [dcc.Store(id=Job(name)._id(part), storage_type=storage)
            for name in JOBS for part, storage in _PARTS.items()]


def new_run() -> str:
    """A run's own id: it ties the run's progress to its outcome."""
    return uuid.uuid4().hex


def finish(job: Job, run: str, question: Mapping, status: str, result: object) -> str:
    """The job's last step: its document and then its outcome into the shell's stores; returns
    ``run``, for the job's ``ended`` Output.

    The document first: each ``set_props`` of a background job reaches the page with the next poll,
    and a poll between the two delivered the outcome alone. The page then showed "Done" and drew its
    ranking from the result store (a State) before the document was there: an empty table that no
    later change redrew (seen once at load 7). The outcome is what pages react to, so it comes last.
    """
    set_props(job.result, {"data": result})
    set_props(job.outcome, {"data": {"run": run, "question": dict(question), "status": status}})
    return run


def refuse(job: Job, message: str) -> None:
    """Say why a run does not start or did not finish (the kept result stays). A refusal because
    the session already has a run going is marked ``waiting``: it holds only until that run ends."""
    notice = {"notice": message, "waiting": True} if message == REFUSALS["busy"] else {"notice": message}
    set_props(job.progress, {"data": notice})


# When any run ends (its ``ended`` store is written) or is cancelled, a "wait for your other run"
# notice of any kind of run no longer holds: it is cleared, and the page shows that run's kept
# result (or none).
clientside_callback(
    """function(ended, cancelled, progress) {
        const noUpdate = window.dash_clientside.no_update;
        return progress.map(p => (p && p.waiting) ? null : noUpdate);
    }""",
    Output({"type": "inerterlab-job", "job": ALL, "part": "progress"}, "data", allow_duplicate=True),
    Input({"type": "inerterlab-job", "job": ALL, "part": "ended"}, "data"),
    Input({"type": "inerterlab-job", "job": ALL, "part": "cancelled"}, "data"),
    State({"type": "inerterlab-job", "job": ALL, "part": "progress"}, "data"),
    prevent_initial_call=True,
)


def progress(run: str, question: Mapping, done: int, total: int, label: str | None = None) -> dict:
    """What a job hands to ``set_progress``: where it is, and the question it answers."""
    return {"run": run, "question": dict(question), "done": done, "total": total,
            "label": label if label is not None else f"{done}/{total}"}


def note_cancel(job: Job, cancel: str) -> Callable[[int | None, Mapping | None], str | None]:
    """The callback that keeps which run of ``job`` its Cancel button (id ``cancel``) ended, so the
    page says it was cancelled instead of waiting for it; returns the callback's function."""

    @callback(Output(job.cancelled, "data"), Input(cancel, "n_clicks"), State(job.progress, "data"),
              prevent_initial_call=True)
    def cancelled(clicks, progress):
        if not clicks:  # the page opened again: Dash calls this callback, whose output is the shell's
            raise PreventUpdate
        return (progress or {}).get("run")

    return cancelled


def background_run(job: Job, cancel: str):
    """The decorator of ``job``'s background callback, ``f(set_progress, request)``: its Input the
    ``request`` store, its one Output ``ended``, Dash's ``running`` flag and progress into the shell's
    stores, the button ``cancel`` (an id) ending it, failures into ``progress`` (:func:`on_error`)."""
    return callback(
        Output(job.ended, "data"),  # its own Output, so that no other run's start ends it (see above)
        Input(job.request, "data"),
        background=True,
        interval=500,
        running=[(Output(job.running, "data"), True, False)],
        cancel=[Input(cancel, "n_clicks")],
        progress=[Output(job.progress, "data")],
        on_error=on_error(job),
        prevent_initial_call=True,
    )


def on_error(job: Job):
    """The ``on_error`` of a run's background callback: the message goes into the run's progress
    store (in the shell, so it reaches a page opened meanwhile); the outputs keep their values."""

    def handler(error: BaseException):
        refuse(job, job_message(error))
        return None

    return handler


@dataclass(frozen=True)
class JobView:
    """What a page shows of its run.

    ``state`` is idle, starting, running, finishing, finished, failed, cancelled or orphaned (the
    page was reloaded while it ran); ``question`` the settings to show (None: leave the controls);
    ``show_result`` whether the kept result answers that question; ``bar`` (value [%], label);
    ``cancellable`` whether Cancel can end the run: only once the run's own progress has come, since
    Dash's renderer learns the job's handle from the reply that started it, and a Cancel clicked
    before that reply ended nothing (the run went on to its end with the page saying nothing).
    """

    state: str
    question: dict | None
    status: str
    tone: str  # "muted", "danger" or "warning"
    bar: tuple[float, str]
    show_result: bool
    cancellable: bool = False

    @property
    def running(self) -> bool:
        return self.state in ("starting", "running", "finishing")

    def status_line(self, text: str | None = None) -> html.Span:
        """``text`` (default the status) in the view's tone, for the page's status line."""
        return html.Span(self.status if text is None else text, className=_TONE_CLASS[self.tone])

    def controls(self, text: str | None = None) -> tuple:
        """The values of :func:`control_outputs`: the status line (``text``, default the status), the
        bar's value and label, Run's ``disabled`` (while the run goes on) and Cancel's (unless
        :attr:`cancellable`)."""
        return self.status_line(text), *self.bar, self.running, not self.cancellable


def control_outputs(status: str, bar: str, run: str, cancel: str) -> list[Output]:
    """The Outputs by which a page shows its run (:meth:`JobView.controls`, in that order): the
    status line's children, the ``dbc.Progress`` bar's value and label, Run's and Cancel's disabled."""
    return [Output(status, "children"), Output(bar, "value"), Output(bar, "label"), Output(run, "disabled"),
            Output(cancel, "disabled")]


#: Bootstrap's text class of each :attr:`JobView.tone`.
_TONE_CLASS = {"muted": "", "danger": "text-danger", "warning": "text-warning-emphasis"}


def view(progress: Mapping | None, running: object, outcome: Mapping | None, cancelled: object,
         request: Mapping | None, describe: Callable[[Mapping], str]) -> JobView:
    """The page's view of its run from the run's stores (:meth:`Job.watched`, in its order).

    Parameters
    ----------
    progress, running, outcome, cancelled, request
        The stores' data (see the module's docstring); None where empty.
    describe : callable
        ``describe(question) -> str``: the question in a few words (``"N = 5 (388 networks), J1w"``).
    """
    progress, outcome = progress or {}, outcome or {}
    kept = outcome.get("question")
    run = progress.get("run")
    asked = progress.get("question") if run else None
    fresh = bool(run) and run != outcome.get("run")  # a run that has not delivered (yet)
    # The progress shown is the asked run's own (not an earlier cancelled, failed or orphaned run's);
    # without a request (a reload forgets it) nothing newer was asked.
    own = not request or run == request.get("run")
    if running is True and not (fresh and own):
        # Run clicked; the job's first progress is on its way
        return JobView("starting", None, "Starting …", "muted", (0.0, "starting"), bool(outcome))
    if running is True and "notice" not in progress:
        total = progress.get("total") or 1
        done = progress.get("done", 0)
        state = "finishing" if done >= total else "running"
        return JobView(state, asked, f"Running: {describe(asked)}. The run goes on while you visit other pages; "
                       "its result is shown here when it is done.", "muted",
                       (100.0 * done / total, progress.get("label", "")), kept == asked, cancellable=True)
    if "notice" in progress:
        return JobView("failed", kept, progress["notice"], "danger", (0.0, ""), bool(outcome))
    if fresh and cancelled == run:
        return JobView("cancelled", asked, f"Cancelled at {progress.get('label', '')}: {describe(asked)}. Nothing "
                       "partial is kept; Run starts it again.", "warning", (0.0, ""), kept == asked)
    if fresh and running is None:
        return JobView("orphaned", asked, f"The run of {describe(asked)} did not finish on this page (it was "
                       "reloaded while the run went on), so its result cannot be shown; Run starts it again.",
                       "warning", (0.0, ""), kept == asked)
    if fresh:  # over in this window, the result on its way in the same reply
        return JobView("finishing", asked, f"Running: {describe(asked)}.", "muted", (100.0, "finishing"),
                       kept == asked)
    if outcome:
        return JobView("finished", kept, outcome.get("status", ""), "muted",
                       (100.0, progress.get("label", "")) if run else (0.0, ""), True)
    return JobView("idle", None, "", "muted", (0.0, ""), False)

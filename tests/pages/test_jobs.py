"""A background run as the pages show it (pages/_jobs.py), and the pages' callbacks that show it:
the question in the controls when a page opens again, the status, the bar, the kept result."""

from __future__ import annotations

import json

import dash
import pytest
from dash._utils import stringify_id

from pages import _jobs as jobs
from pages._ids import CatalogueIds
from tests.pages.conftest import in_callback

ASKED = {"param": "m2", "start": 200.0, "stop": 600.0, "n": 40}
EARLIER = {"param": "k2", "start": 2e4, "stop": 1.5e5, "n": 3}


def describe(question):
    return f"{question['param']} × {question['n']}"


def at(run, question, done, total):
    return jobs.progress(run, question, done, total)


FINISHED = {"run": "r1", "question": EARLIER, "status": "Done: 3 points."}

# progress, running, outcome, cancelled, request -> state, question shown, the kept result shown, bar, words,
# whether Cancel can end the run
R2 = {"run": "r2", "question": ASKED}
ROWS = [
    (None, None, None, None, None, "idle", None, False, (0.0, ""), "", False),
    (at("r1", EARLIER, 3, 3), False, FINISHED, None, None, "finished", EARLIER, True, (100.0, "3/3"), "Done: 3 points.",
     False),
    # After a reload the bar of a finished run is not known, the run and its result are.
    (None, None, FINISHED, None, None, "finished", EARLIER, True, (0.0, ""), "Done: 3 points.", False),
    # Run clicked, no step of the new run yet: not the last run's "Done", and no Cancel yet (Dash's renderer
    # does not know the job: a Cancel now would end nothing).
    (at("r1", EARLIER, 3, 3), True, FINISHED, None, R2, "starting", None, True, (0.0, "starting"), "Starting", False),
    (at("r2", ASKED, 15, 40), True, FINISHED, None, R2, "running", ASKED, False, (37.5, "15/40"), "Running: m2 × 40",
     True),
    (at("r2", ASKED, 40, 40), True, FINISHED, None, R2, "finishing", ASKED, False, (100.0, "40/40"),
     "Running: m2 × 40", True),
    # Run clicked after a cancelled (or failed, or orphaned) run: that run's progress is not this one's.
    (at("r2", ASKED, 15, 40), True, FINISHED, "r2", {"run": "r3"}, "starting", None, True, (0.0, "starting"),
     "Starting", False),
    (at("r2", ASKED, 15, 40), True, None, None, {"run": "r3"}, "starting", None, False, (0.0, "starting"),
     "Starting", False),
    ({"notice": "The worker running this job stopped"}, True, FINISHED, None, {"run": "r3"}, "starting", None, True,
     (0.0, "starting"), "Starting", False),
    (at("r2", ASKED, 15, 40), False, FINISHED, "r2", R2, "cancelled", ASKED, False, (0.0, ""),
     "Cancelled at 15/40: m2 × 40", False),
    # The cancelled run asked what the kept result answers (Tab. 2 run again): that one stays.
    (at("r2", EARLIER, 1, 3), False, FINISHED, "r2", None, "cancelled", EARLIER, True, (0.0, ""), "Cancelled at 1/3",
     False),
    # An older run's Cancel says nothing about this one, whose result is on its way.
    (at("r2", ASKED, 40, 40), False, FINISHED, "r0", R2, "finishing", ASKED, False, (100.0, "finishing"), "Running",
     False),
    # Reloaded while it ran: no poll is left, and the page says so.
    (at("r2", ASKED, 15, 40), None, FINISHED, None, None, "orphaned", ASKED, False, (0.0, ""), "reloaded while the run",
     False),
    ({"notice": "The worker running this job stopped"}, False, FINISHED, None, R2, "failed", EARLIER, True, (0.0, ""),
     "The worker running this job stopped", False),
    ({"notice": "You already have a job queued or running"}, None, None, None, None, "failed", None, False, (0.0, ""),
     "You already have a job", False),
]


@pytest.mark.parametrize("progress, running, outcome, cancelled, asked, state, question, show, bar, words, cancel",
                         ROWS)
def test_view_of_a_run(progress, running, outcome, cancelled, asked, state, question, show, bar, words, cancel):
    view = jobs.view(progress, running, outcome, cancelled, asked, describe)
    assert (view.state, view.question, view.show_result) == (state, question, show)
    assert view.bar[1] == bar[1] and view.bar[0] == pytest.approx(bar[0])
    assert words in view.status
    assert view.running == (state in ("starting", "running", "finishing"))
    assert view.tone == {"failed": "danger", "cancelled": "warning", "orphaned": "warning"}.get(state, "muted")
    _, _, _, run_disabled, cancel_disabled = view.controls()
    assert (run_disabled, cancel_disabled) == (view.running, not cancel)


def test_the_shell_has_every_runs_stores_and_the_trigger_and_the_running_flag_forget_a_reload():
    stores = {stringify_id(s.id): s for s in jobs.shell_stores()}
    for name in jobs.JOBS:
        job = jobs.Job(name)
        for part in ("progress", "outcome", "result", "cancelled"):
            assert stores[stringify_id(getattr(job, part))].storage_type == "session"
        # An empty session store sets its data to null as the app loads: the background
        # callback's Input must not, or every run would start on every page.
        request = stores[stringify_id(job.request)]
        assert request.storage_type == "memory" and getattr(request, "data", None) is None
        assert stores[stringify_id(job.running)].storage_type == "memory"
        assert stores[stringify_id(job.ended)].storage_type == "memory"
    assert len(stores) == 7 * len(jobs.JOBS)


def test_no_two_background_callbacks_share_their_outputs():
    # Dash's renderer ends a running job when a background callback with the same Outputs starts
    # ("oldJob"); with none, a Tab. 2 ended the session's sweep instead of being told to wait.
    from dash._callback import GLOBAL_CALLBACK_MAP

    from app import app

    def spec(output) -> str:  # a string, an Output, or a list of them, as the map holds it
        return json.dumps([str(o) for o in output]) if isinstance(output, (list, tuple)) else str(output)

    wiring = {**GLOBAL_CALLBACK_MAP, **app.callback_map}.values()
    outputs = [spec(c["output"]) for c in wiring if c.get("background")]
    # The catalogue, Tab. 2, the sweep, /ride's study, /catalogue's ceilings, /synthesis's ceiling and search.
    assert len(outputs) == 7
    assert "[]" not in outputs and len(set(outputs)) == len(outputs)
    for name in jobs.JOBS:
        assert sum(stringify_id(jobs.Job(name).ended) in o for o in outputs) == 1


def test_on_error_puts_the_message_where_any_page_finds_it():
    from background import JOB_MESSAGE

    job = jobs.Job("sweep")
    returned, written = in_callback(jobs.on_error(job), RuntimeError(JOB_MESSAGE + "Run it again.\nTraceback"))
    assert returned is None and written == {stringify_id(job.progress): {"data": {"notice": "Run it again."}}}


# -- /catalogue ---------------------------------------------------------------------------------

def catalogue():
    from pages import catalogue as page  # registered by app.py

    return page


def catalogue_question(**given):
    from pages import _catalogue_model as model

    return {**model.default_state(), **given}


TEXT_IDS = [{"type": CatalogueIds.TEXT, "param": name} for name in ("m1", "m2", "k1", "k2", "kappa", "speed")]


def show_run(progress, running, outcome, cancelled, linked, request=None):
    """The catalogue's show_run (status, bar, buttons, the shown run)."""
    page = catalogue()
    return in_callback(page.show_run, progress, running, outcome, cancelled, request, linked,
                       prop_id=f"{stringify_id(page.JOB.progress)}.data")[0]


def restore_question(progress, running, outcome, cancelled, linked, opened: bool = True):
    """The catalogue's restore_question as Dash calls it: on the page's opening, or when its link store changes."""
    page = catalogue()
    return in_callback(page.restore_question, CatalogueIds.RUN.value, progress, running, outcome, cancelled, None,
                       linked, prop_id=None if opened else f"{stringify_id(page.JOB.progress)}.data",
                       outputs=[None, None, [{"id": i, "property": "value"} for i in TEXT_IDS], None, None, None,
                                None])[0]


def test_the_catalogue_opens_on_the_question_of_the_running_run():
    asked = catalogue_question(n=5, measure="J1w", k2=120e3)
    status, value, label, run_disabled, cancel_disabled, shown = show_run(
        at("r2", asked, 15, 388), True, None, None, None, request={"run": "r2"})
    assert "Running: N = 5 (388 networks) for J1w" in str(status)
    assert (value, label) == (pytest.approx(100 * 15 / 388), "15/388")
    assert (run_disabled, cancel_disabled, shown) == (True, False, None)
    car, axle, texts, road, measure, n, bridges = restore_question(at("r2", asked, 15, 388), True, None, None, None)
    assert car == "quarter" and axle is dash.no_update
    assert texts == ["30", "350", "230000", "120000", "5e-07", "25"] and (road, measure, n) == ("kappa", "J1w", "5")
    assert bridges is False
    # Any later call (Dash never makes one) leaves the controls to the user.
    with pytest.raises(dash.exceptions.PreventUpdate):
        restore_question(at("r2", asked, 16, 388), True, None, None, None, opened=False)


def test_the_catalogue_opens_on_a_run_with_bridges_with_its_switch_on():
    asked = catalogue_question(n=5, bridges=True)
    assert "Running: N = 5 with bridges (448 networks) for J1" in str(
        show_run(at("r3", asked, 15, 448), True, None, None, None)[0])
    assert restore_question(at("r3", asked, 15, 448), True, None, None, None)[6] is True


def test_the_catalogue_shows_a_finished_run_and_its_question_when_opened_again():
    asked = catalogue_question(n=4, measure="J5")
    outcome = {"run": "r2", "question": asked, "status": "Done: 83 networks ranked by J5"}
    status, *_, shown = show_run(at("r2", asked, 83, 83), False, outcome, None, None)
    assert "Done: 83 networks" in str(status) and shown == "r2"
    *_, measure, n, _ = restore_question(at("r2", asked, 83, 83), False, outcome, None, None)
    assert (measure, n) == ("J5", "4")


def test_a_link_with_another_question_keeps_its_controls_and_hides_the_run():
    asked = catalogue_question(n=4, measure="J5")
    outcome = {"run": "r2", "question": asked, "status": "Done: 83 networks ranked by J5"}
    linked = catalogue_question(n=3, measure="J3")
    out = show_run(at("r2", asked, 83, 83), False, outcome, None, linked)
    assert out[5] is None  # no ranking of another question
    assert "Your last run asked N = 4 (83 networks) for J5" in str(out[0])
    with pytest.raises(dash.exceptions.PreventUpdate):  # the link's controls stay
        restore_question(at("r2", asked, 83, 83), False, outcome, None, linked)
    # The same question in the link: the run is shown.
    same = show_run(at("r2", asked, 83, 83), False, outcome, None, dict(asked))
    assert same[5] == "r2"


def test_the_restoring_callback_is_called_once_as_the_page_opens():
    # As Inputs, a poll's change of a store requested with the page's opening made Dash drop that initial call
    # (its renderer keeps one of two requests of a callback, and not the initial one): the controls kept their
    # defaults beside a run of another question.
    from dash._callback import GLOBAL_CALLBACK_MAP

    from app import app

    page = catalogue()
    stores = {stringify_id(getattr(page.JOB, part)) for part in ("progress", "running", "outcome", "cancelled",
                                                                  "request")}
    wirings = {**GLOBAL_CALLBACK_MAP, **app.callback_map}
    for output in (f"{CatalogueIds.N}.value", f"{page.CarIds.KIND}.value"):  # both restore_question's
        wiring = next(c for key, c in wirings.items() if f"..{output}.." in key)
        inputs = {i["id"] for i in wiring["inputs"]}
        assert inputs == {CatalogueIds.RUN.value} and wiring["inputs"][0]["property"] == "id"
        assert stores <= {s["id"] for s in wiring["state"]}


def test_a_bad_box_turns_red_with_its_message_under_it():
    names = ("m1", "m2", "k1", "k2", "kappa", "speed")
    ids = [{"type": CatalogueIds.TEXT, "param": name} for name in names]
    invalid, messages = catalogue().check_boxes(["30", "heavy", "230000", "50000", "5e-7", "-3"], ids)
    assert invalid == [False, True, False, False, False, True]
    assert "m₂ body mass [kg] must be a number, got 'heavy'" in messages[1]
    assert "V speed" in messages[5] and messages[0] == messages[2] == ""
    assert catalogue().check_boxes(["30", "350", "230000", "50000", "5e-7", "25"], ids) == ([False] * 6, [""] * 6)


def test_opening_the_page_again_does_not_start_a_run():
    page = catalogue()
    with pytest.raises(dash.exceptions.PreventUpdate):
        page.ask(None, [], [], "kappa", "J1", "3")
    with pytest.raises(dash.exceptions.PreventUpdate):
        page.cancelled(None, at("r1", {}, 1, 3))
    assert page.cancelled(1, at("r1", {}, 1, 3)) == "r1"


def test_a_request_not_made_by_ask_is_checked_again():
    page = catalogue()
    steps = []
    _, written = in_callback(page.run, steps.append, {"run": "r9", "question": catalogue_question(n=9, m2=-1.0)})
    notice = written[stringify_id(page.JOB.progress)]["data"]["notice"]
    assert "number of elements must be 1 to 6" in notice and "m₂ body mass" in notice and steps == []


def test_a_finished_job_writes_its_document_before_its_outcome(monkeypatch):
    """Each set_props of a background job reaches the page with the next poll: the outcome (what the
    pages react to, "Done" and the shown run) must not arrive before the document it shows."""
    written = []
    monkeypatch.setattr(jobs, "set_props", lambda component, props: written.append((component, props)))
    job = jobs.Job("catalogue")
    assert jobs.finish(job, "r1", {"n": 2}, "Done: 6 networks.", {"networks": []}) == "r1"
    assert [component for component, _ in written] == [job.result, job.outcome]
    assert written[0][1] == {"data": {"networks": []}}
    assert written[1][1]["data"]["run"] == "r1"

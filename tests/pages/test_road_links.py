"""/road with a network linked from /catalogue (``?network=``): the layout and callback called
directly, the linked design's run against ``core.simulate`` of that network."""

from urllib.parse import parse_qsl, urlparse

import numpy as np
import pytest

from app import app  # noqa: F401  (registers the pages)
from core.catalogue.build import strut_network
from core.catalogue.structures import Strut
from core.presets import load_preset
from core.road_profiles import RoadTest
from core.simulate import simulate
from pages import _road_model as model
from pages import road as page
from pages._ids import RoadIds as Ids
from pages._links import encode_network
from tests.pages.test_road import call, f4


def catalogue_network():
    """A network the catalogue builds and links: strut s(b,p(c,k)) in a quarter car."""
    car = {"m1": 30.0, "m2": 350.0, "k1": 230e3, "k2": 50e3}
    return strut_network(Strut.parse("s(b,p(c,k))"), {"b": 900.0, "c": 8000.0, "kb": 3e4}, car)


def found_in(tree) -> dict:
    found = {}

    def walk(component):
        cid = getattr(component, "id", None)
        if isinstance(cid, str):
            found[cid] = component
        children = getattr(component, "children", None)
        for child in children if isinstance(children, (list, tuple)) else [children]:
            if hasattr(child, "to_plotly_json"):
                walk(child)

    walk(tree)
    return found


NETWORK = catalogue_network()
LINK = encode_network(NETWORK.to_dict())


def test_a_linked_network_is_the_design_beside_s1_with_its_own_values():
    found = found_in(page.layout(network=LINK))
    design_id = found[Ids.DESIGN].value
    assert model.is_linked(design_id) and found[Ids.LINK_PROBLEMS].is_open is False
    assert design_id in [o["value"] for o in found[Ids.DESIGN].options]
    run, _, _, title, *_, classroom, lab, note, _ = call(design=design_id)
    # The design's run is core.simulate of the linked network, values as linked; S1 is S1's.
    own = simulate(NETWORK, RoadTest())
    s1 = simulate(load_preset("s1").network, RoadTest())
    stride = int(round(run["dt"] / 1e-3))
    assert [car["name"] for car in run["cars"]] == ["S1", model.LINKED_NAME]
    np.testing.assert_allclose(f4(run["cars"][1]["body"]), own.body[::stride], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(f4(run["cars"][0]["body"]), s1.body[::stride], rtol=1e-6, atol=1e-9)
    assert run["cars"][1]["peak_acc"] == pytest.approx(own.peak["body_acc"], abs=1e-4)
    assert run["cars"][1]["inerter"] is True
    assert title.startswith("S1 and linked network over")
    # The page's own links carry the network.
    for href in (classroom, lab):
        query = dict(parse_qsl(urlparse(href).query))
        assert query["network"] == LINK and "design" not in query
    assert model.from_query(dict(parse_qsl(urlparse(lab).query))).design == design_id
    assert note[-1].children.endswith("linked network: as linked")


def test_comfort_tuning_tunes_the_presets_only_and_says_so():
    design_id = model.LINKED + LINK
    run, *_, note, _ = call(design=design_id, tuning="comfort")
    own = simulate(NETWORK, RoadTest())
    stride = int(round(run["dt"] / 1e-3))
    np.testing.assert_allclose(f4(run["cars"][1]["body"]), own.body[::stride], rtol=1e-6, atol=1e-9)
    assert any(getattr(n, "children", None) == model.LINKED_TUNING_NOTE for n in note)
    # Under the paper's tuning the note is not there.
    *_, paper_note, _ = call(design=design_id, tuning="paper")
    assert all(getattr(n, "children", None) != model.LINKED_TUNING_NOTE for n in paper_note)


@pytest.mark.parametrize(
    "link, message",
    [("%%%not-base64", "not URL-safe base64 of a network's JSON"),
     ("eyJpbnB1dCI6IDF9", "branches")],  # {"input": 1}
)
def test_a_bad_link_alerts_naming_the_problem_and_keeps_the_default_design(link, message):
    found = found_in(page.layout(network=link))
    assert found[Ids.DESIGN].value == model.DEFAULT_DESIGN
    alert = found[Ids.LINK_PROBLEMS]
    texts = [div.children for div in alert.children]
    assert alert.is_open is True and len(texts) == 1
    assert "the linked network was not loaded, showing S2" in texts[0] and message in texts[0]


def test_an_invalid_linked_network_names_its_fault():
    bad = load_preset("s2").network.to_dict()
    bad = {**bad, "branches": [dict(b, element="dashpot") if b["name"] == "F" else b for b in bad["branches"]]}
    problems = model.from_query({"network": encode_network(bad)}).problems
    assert len(problems) == 1 and "unknown element 'dashpot'" in problems[0]

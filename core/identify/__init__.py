"""Identifying a real device from a broadband rig test (issue 21): its frequency response and physical models.

A recording of x(t) and F(t) -- the paper's sinusoids, a stepped sine, a multisine, a sweep, random
motion; several files -- or a table of the measured response gives:

1. the dynamic stiffness F/X (:func:`measure_frequency_response`, ``frf``): read at its own lines for
   periodic excitation, by Welch's H1, H2 and coherence otherwise, with a confidence band and the
   excited band;
2. physical models, each passive and a catalogue strut in its linear part (``models``): an ideal
   inerter, an inerter with a series stiffness, that with its own parallel damping, an inerter with
   parallel damping, with Coulomb friction, behind a backlash -- fitted by least squares in the time
   domain (``fit``), or to a table in the frequency domain, each with its residual so that a user sees
   which physics the data support;
3. :func:`identify` runs it all and picks the simplest adequate model (``run``).

Y(s) = num/den is force per relative velocity, coefficients ascending (as ``pr``/``realise`` take
them). docs/identify.md has the formulas and their sources.
"""

from core.identify.fit import ModelFit, fit_frequency_response, fit_time_domain
from core.identify.frf import FrequencyResponse, confidence_radius, measure_frequency_response
from core.identify.models import LINEAR, MODELS, admittance, dynamic_stiffness, model_force, strut_of
from core.identify.run import Identification, choose, identify
from core.identify.table import read_frf_table

__all__ = [
    "LINEAR",
    "MODELS",
    "FrequencyResponse",
    "Identification",
    "ModelFit",
    "admittance",
    "choose",
    "confidence_radius",
    "dynamic_stiffness",
    "fit_frequency_response",
    "fit_time_domain",
    "identify",
    "measure_frequency_response",
    "model_force",
    "read_frf_table",
    "strut_of",
]

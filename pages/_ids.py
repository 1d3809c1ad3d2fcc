"""Component ids of every page, as constants: a typo is an AttributeError, not a silent no-op."""

from __future__ import annotations

from enum import StrEnum


class AppIds(StrEnum):
    """Ids of the shell (app.py)."""

    STORE = "app-store"  # app-wide state carried between pages (JSON-ready dict)
    NAVBAR = "app-navbar"


class HomeIds(StrEnum):
    GRAPH = "home-benefit-graph"
    K2 = "home-k2-slider"
    READOUT = "home-readout"


class ExplorerIds(StrEnum):
    # Pattern-matching types: {"type": SLIDER, "param": "k2"} and {"type": TEXT, "param": "k2"}.
    SLIDER = "explorer-slider"
    TEXT = "explorer-text"
    GRAPH = "explorer-graph"
    XSCALE = "explorer-xscale"
    YSCALE = "explorer-yscale"
    ALERT = "explorer-alert"
    J1 = "explorer-j1"
    J2 = "explorer-j2"
    IMPROVEMENT = "explorer-improvement"
    IMPROVEMENT_J2 = "explorer-improvement-j2"
    QUERY = "explorer-query"  # the canonical query string of the last good state
    URL_SINK = "explorer-url-sink"
    PRESET = "explorer-preset"
    OPTIMISE = "explorer-optimise"
    OPTIMISE_STATUS = "explorer-optimise-status"
    COPY = "explorer-copy"
    DEVICE_ON = "explorer-device-on"
    DEVICE_SHAPE = "explorer-device-shape"
    # Pattern-matching type {"type": DEVICE_VALUE, "param": "mass"}.
    DEVICE_VALUE = "explorer-device-value"
    DEVICE_READOUT = "explorer-device-readout"
    PAPER_NOTE = "explorer-paper-note"


class OptimizerIds(StrEnum):
    RUN = "optimizer-run"
    CANCEL = "optimizer-cancel"
    PROGRESS = "optimizer-progress"
    STATUS = "optimizer-status"
    RESULT = "optimizer-result"  # Table2Result.to_dict()
    TABLE = "optimizer-table"
    SUMMARY = "optimizer-summary"
    FIG9 = "optimizer-fig9"
    FIG10 = "optimizer-fig10"
    CSV = "optimizer-csv-button"
    DOWNLOAD = "optimizer-download"
    SWEEP_PARAM = "optimizer-sweep-param"
    SWEEP_START = "optimizer-sweep-start"
    SWEEP_STOP = "optimizer-sweep-stop"
    SWEEP_N = "optimizer-sweep-n"
    SWEEP_RUN = "optimizer-sweep-run"
    SWEEP_CANCEL = "optimizer-sweep-cancel"
    SWEEP_PROGRESS = "optimizer-sweep-progress"
    SWEEP_STATUS = "optimizer-sweep-status"
    SWEEP_RESULT = "optimizer-sweep-result"
    SWEEP_GRAPH = "optimizer-sweep-graph"
    SWEEP_TABLE = "optimizer-sweep-table"
    SWEEP_CSV = "optimizer-sweep-csv-button"
    SWEEP_DOWNLOAD = "optimizer-sweep-download"

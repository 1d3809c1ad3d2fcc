"""InerterLab engine: two-terminal masses (inerters) in passive suspensions.

Pure numerics (numpy, scipy, python-control, pandas); never imports dash or plotly.
Equation numbers refer to the paper in ``shared/paper``.
"""

from core.errors import InerterLabError

__all__ = ["InerterLabError"]

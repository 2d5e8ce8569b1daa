"""Semi-analytical hydroelastic reference: Wagner theory with dry beam modes for an elastic wedge or
an inclined panel entering calm water at constant speed (docs/HYDROELASTIC.md).

modes (dry modes) -> operators (Wagner operators of the wetted interval) -> model (modal momentum
equations, contact point, RK4) -> case_theory (the model that fits a case, in probe columns).
numpy and scipy only.
"""

from .case_theory import TheoryResult, theory_for_case
from .model import Solution, solve
from .modes import Strip, dry_modes
from .operators import OneSidedPanel, SymmetricWedge
from ...errors import NoTheory, WagnerBreakdown

__all__ = ["NoTheory", "OneSidedPanel", "Solution", "Strip", "SymmetricWedge", "TheoryResult", "WagnerBreakdown",
           "dry_modes", "solve", "theory_for_case"]

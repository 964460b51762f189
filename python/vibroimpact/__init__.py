# SPDX-License-Identifier: MIT
"""vibroimpact: the dynamics of vibroimpact machines (shake-out grids, vibrating screens).

The C++ library from Python, with NumPy arrays (docs/python.md). SI units everywhere; any
case value may be a quantity text with units ("5280 kN/m").

    import vibroimpact as vi
    case = vi.Case.from_file("examples/paper_dual_spring.toml")
    case.set("support.offset", "33 mm")
    run = vi.simulate(case)            # run.time_series, run.impacts, run.summary
    study = vi.sweep(case, ["support.offset=20mm:45mm:26"])
    vi.plotting.regime_map(study)

Errors: bad input raises vibroimpact.InputError (subclasses CaseFileError, InvalidCase,
InvalidOption) with .key, .file and .line.
"""
from . import _core
from ._core import (
    Case,
    MachineState,
    RegimeReport,
    Simulation,
    SweepResult,
    analyse_regime,
    design,
    find_attractors,
    find_periodic_orbit,
    flow_map,
    identify,
    initial_state,
    next_stroboscopic_instant,
    simulate,
    sweep,
)
from ._errors import CaseFileError, InputError, InvalidCase, InvalidOption, OutputError, UserError
from . import _case, _frames
from . import plotting

__version__ = _core.__version__

# Case: the dict constructor and set() of any key are Python (vibroimpact/_case.py).
Case.from_dict = staticmethod(_case.from_dict)
Case.from_dict.__doc__ = _case.from_dict.__doc__
Case.to_dict = _case.to_dict
Case.set = _case.set_value
Case.update = _case.update
Case.__getitem__ = Case.get
Case.__setitem__ = _case.set_value

Simulation.to_pandas = _frames.simulation_frame
Simulation.impacts_frame = _frames.impacts_frame
SweepResult.table = _frames.sweep_table
SweepResult.to_pandas = _frames.sweep_frame

__all__ = [
    "Case", "MachineState", "RegimeReport", "Simulation", "SweepResult",
    "simulate", "initial_state", "flow_map", "find_periodic_orbit", "next_stroboscopic_instant",
    "analyse_regime", "find_attractors", "sweep", "identify", "design",
    "UserError", "InputError", "CaseFileError", "InvalidCase", "InvalidOption", "OutputError",
    "plotting", "__version__",
]

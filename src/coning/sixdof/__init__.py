"""6-DoF flight of a rigid, rotationally symmetric bullet with linear aerodynamics (issue 8), and the
measurements that check the coning theory against it.

Equations of motion (McCoy, Modern Exterior Ballistics (MEB) ch. 9, vector form). State: CG
position ``r``, CG velocity ``v``, unit spin-axis vector ``x`` and the angular momentum about the
CG ``H``. For a symmetric body ``H = Ix p x + Iy (x × dx/dt)``, so without resolving the spin
angle::

    dr/dt = v
    m dv/dt = F + m g
    dx/dt = (H × x) / Iy          p = (H·x) / Ix
    dH/dt = M                     (so Ix dp/dt = M·x)

With ``u = v - w`` the air-relative velocity, ``V = |u|``, ``k = rho S / 2`` and
``sin²α = 1 - (u·x)²/V²`` (MEB ch. 9)::

    drag            -k (CD0 + CDα² sin²α) V u       (CD0: the point mass's drag, ``aero_from_model``)
    lift             k CLα (V² x - (u·x) u)
    Magnus force     k d CNpα p (u × x)
    overturning      k d CMα V (u × x)
    pitch damping    k d² (CMq + CMα̇) V ω⊥,   ω⊥ = (H - Ix p x)/Iy
    spin damping     k d² Clp V p x
    Magnus moment    k d² CMpα p (u - (u·x) x)

The signs are McCoy's: reduced to small yaw these equations give his linear-theory
``H = CLα* - ky⁻²(CMq+CMα̇)*`` and ``T = CLα* + kx⁻² CMpα*`` (MEB ch. 10, ``stability.dynamic_stability``),
which the tests check by comparing the simulated epicycle (frequencies and damping) with linear theory.
The Magnus-force sign convention (positive CNpα pushes a RH-spinning bullet whose nose is right of the
air flow downward) cannot be checked that way: CNpα does not enter T, and no bundled profile gives it.

Frame and air: the point-mass solver's (``trajectory.py``): x along the line of sight, y up, z right,
muzzle at (0, -sight height, 0); density and speed of sound from ``trajectory.air_function``. Angles of
the spin axis are "aircraft-type" pitch (nose up +) and yaw (nose right +), combined as the complex
``pitch + i yaw`` (the paper's wind-axes plot; a RH bullet's modes turn clockwise in it).

Layers, each on SI numbers: the equations of motion and the integrator (``simulate``); measurements
on a flight, the paper's method of study (``running_mean`` of Eq 1, ``fit_epicycle``, ``cg_orbit``,
``deflection_angle``, ``trim_late``); linear theory along a flight (``linear_theory``); and
what ``coning simulate`` reports (``Validation``). The comparison itself, ``coning.simulation.validate``
(a profile's shot flown and each measurement set beside its analytic value from ``solution``), is in the
library: this package is physics core and imports nothing above it. numpy and
scipy are imported here, so the CLI imports this module only inside the ``simulate`` command.
"""

from ..errors import SimulationError  # noqa: F401 (re-exported)
from .dynamics import (  # noqa: F401
    DEFAULT_SAMPLE,
    MAX_ALPHA,
    MAX_TIME,
    MIN_SPEED,
    POINT_MASS_DRAG,
    STEP_PHASE,
    VACUUM,
    Aero,
    Body,
    Environment,
    Flight,
    Launch,
    Vec,
    aero_from_model,
    default_step,
    environment_of,
    initial_state,
    make_rates,
    relative_attitude,
    rk4_step,
    simulate,
)
from .measurement import (  # noqa: F401
    Epicycle,
    LinearPoint,
    Orbit,
    cg_orbit,
    coning_half_widths,
    deflection_angle,
    epicycle_arms,
    first_maximum,
    fit_epicycle,
    linear_theory,
    position_at_range,
    running_mean,
    theory_along,
    trim_late,
)
from .validation import JUMP_COMPARED, Validation, WindShift, launch_of, wind_shifts  # noqa: F401

"""The written-out fast paths of the integrators give the general code's numbers to the last bit
(docs/performance.md): the point-mass RK4 step, the 6-DoF RK4 step, the merged coefficient lookup."""

from __future__ import annotations

import math
import random
from dataclasses import replace

from coning import aero, drag, profile, sixdof, solution
from coning import trajectory as T
from coning.sixdof import dynamics


def test_point_mass_fused_step_is_the_generic_step():
    prof = profile.load("6.5cm-140-eldm")
    sh = solution.shot(prof)
    model = T._model(sh)
    rates = model.rates
    assert getattr(rates, "rk4", None) is not None  # an even-grid standard table: the fused step
    rng = random.Random(7)
    for _ in range(200):
        s = model.launch(rng.uniform(-0.01, 0.02), rng.uniform(-0.001, 0.001))
        s = (s[0], s[1], s[2], s[3] * rng.uniform(0.2, 1.3), s[4], s[5])  # Mach from 0.5 to 3.3
        x, h = rng.uniform(0.0, 1500.0), rng.uniform(0.01, 60.0)
        assert rates.rk4(x, s, h) == T.rk4_step(rates, x, s, h)


def test_point_mass_modulated_drag_keeps_the_generic_step():
    sh = replace(solution.shot(profile.load("6.5cm-140-eldm")), bc_bands=((600.0, 1.05),))
    model = T._model(sh)
    assert getattr(model.rates, "rk4", None) is None
    s = model.launch(0.001)
    assert T.stepper(model.rates)(0.0, s, 45.72) == T.rk4_step(model.rates, 0.0, s, 45.72)


def test_sixdof_fused_step_is_the_generic_step():
    prof = profile.load(None)
    model = solution.model(prof)
    shot = solution.shot(prof)
    b = prof.bullet
    body = sixdof.Body(mass=b.mass, diameter=b.diameter, ix=model.ix, iy=model.iy)
    launch = sixdof.launch_of(prof, T.zero_elevation(shot), 0.002 + 0.001j, 0j)
    aero_fn, _ = sixdof.aero_from_model(model)
    rates = dynamics.make_rates(body, sixdof.environment_of(shot), aero_fn)
    s = dynamics.initial_state(body, launch)
    for _ in range(50):
        fused = dynamics.rk4_step(rates, s, 4e-5)
        assert fused == dynamics._rk4_step(rates, s, 4e-5)
        s = fused


def test_merged_lines_are_each_line():
    rng = random.Random(3)
    for _ in range(20):
        lines = []
        for _ in range(rng.randint(1, 6)):
            n = rng.randint(2, 9)
            machs = sorted(rng.sample([round(0.1 * k, 2) for k in range(1, 60)], n))
            lines.append(drag._segments(machs, [rng.uniform(-1.0, 3.0) for _ in machs]))
        merged = aero.merged_lines(lines)
        knots = sorted({x for line in lines for x in line.knots[0]})
        probes = [rng.uniform(-1.0, 7.0) for _ in range(300)] + knots
        probes += [math.nextafter(k, math.inf) for k in knots] + [math.nextafter(k, -math.inf) for k in knots]
        for m in probes:
            assert merged(m) == [line(m) for line in lines], m


def test_measured_model_values_are_the_columns():
    prof = profile.load("paper-308-168")
    model = solution.model(prof)
    lines, _ = aero._sources(model)
    values = model.values()
    for m in [0.05 * k for k in range(100)] + list(prof.bullet.aero.mach):
        v = values(m)
        for column, line in lines.items():
            assert getattr(v, column) == line(m), (column, m)

#!/usr/bin/python3
"""Would placing the a = 1/2 repulsion's touch and release inside the step, as bridge events
are placed, cure Verlet's error at contacts? A one-dimensional model of one pair (issue 13).

The pair's surface separation s obeys mu s'' = F(s): the repulsion C sqrt(-s) while s < 0
(C = 35, mu = 0.1: two disks of the run's C = 100 at radius ratio 1.4, about), and for a bound
pair also the bridge's constant pull F_c = 1. Velocity Verlet integrates it, as the engine
does, and "placed" adds the correction the engine applies to a bridge event, for the repulsion:
at a step where the pair touches (s0 > 0 > s1) or lets go (s0 < 0 < s1), with the instant from
s moving linearly through the step, the velocity and separation become those of the force
C (delta)^(1/2) acting over the part of the step in contact instead of what Verlet applied.

Prints, per dt, the energy error of
  free: a head-on collision at closing speed w (no bridge), relative to its kinetic energy,
        mean and worst over 7 phases of the touch within the step;
  bound: a bridged pair oscillating about its rest overlap (F_c / C)^2 with amplitude A,
        after 300 tau, relative to its oscillation energy.
  /usr/bin/python3 studies/time_step/contact_onset_model.py
"""
MU, C, A_EXP, F_C = 0.1, 35.0, 0.5, 1.0


def repulsion(s):
    return C * (-s) ** A_EXP if s < 0 else 0.0


def placed(s0, s1, u1, dt):
    """The correction of a touching or releasing step: (ds, du) of the separation and its rate."""
    a1 = A_EXP + 1
    if s0 >= 0 > s1:  # touch at tau; force grows as (t - tau)^a to r1 at dt
        r1 = repulsion(s1)
        rest = dt - dt * s0 / (s0 - s1)
        return r1 * rest * rest / (a1 * (A_EXP + 2)) / MU, r1 * (rest / a1 - dt / 2) / MU
    if s0 < 0 <= s1:  # release at tau; force falls as (tau - t)^a from r0
        r0 = repulsion(s0)
        tau = dt * s0 / (s0 - s1)
        ds = (r0 * (dt * tau / a1 - tau * tau / (a1 * (A_EXP + 2))) - r0 * dt * dt / 2) / MU
        return ds, (r0 * tau / a1 - r0 * dt / 2) / MU
    return 0.0, 0.0


def verlet(s, u, force, dt, steps, place, stop=None):
    f = force(s)
    for _ in range(steps):
        half = u + 0.5 * dt * f / MU
        s0, s = s, s + dt * half
        f = force(s)
        u = half + 0.5 * dt * f / MU
        if place:
            ds, du = placed(s0, s, u, dt)
            if ds or du:
                s, u = s + ds, u + du
                f = force(s)
        if stop and stop(s, u):
            break
    return s, u


def free_error(w, dt, phase, place):
    s, u = verlet(1e-3 + phase * w * dt, -w, repulsion, dt, 10 ** 7, place,
                  stop=lambda s, u: s > 1e-3 and u > 0)
    return (u * u - w * w) / (w * w)


def bound_error(amplitude, dt, place):
    rest = -(F_C / C) ** 2
    force = lambda s: repulsion(s) - F_C
    energy = lambda s, u: 0.5 * MU * u * u + F_C * s + (
        (2 / 3) * C * (-s) ** 1.5 if s < 0 else 0.0)
    s0 = rest + amplitude
    s, u = verlet(s0, 0.0, force, dt, int(300 / dt), place)
    return (energy(s, u) - energy(s0, 0.0)) / (energy(s0, 0.0) - energy(rest, 0.0))


def main():
    dts = (1e-3, 2.5e-3, 5e-3)
    print("energy error of one a = 1/2 contact under velocity Verlet, without and with the touch"
          " and release placed inside the step")
    print(f"{'case':<28} {'placed':>6} " + " ".join(f"{'dt ' + format(d, 'g'):>21}" for d in dts))
    for w in (0.01, 0.1, 1.0):
        for place in (False, True):
            cells = []
            for dt in dts:
                e = [free_error(w, dt, p / 7, place) for p in range(7)]
                cells.append(f"{sum(e) / 7:+.2e} / {max(abs(x) for x in e):.2e}")
            print(f"{'free, w = ' + format(w, 'g') + ' (mean / worst)':<28} {str(place):>6} "
                  + " ".join(f"{c:>21}" for c in cells))
    for amplitude in (2e-4, 1e-3, 5e-3):
        for place in (False, True):
            cells = [f"{bound_error(amplitude, dt, place):+.2e}" for dt in dts]
            print(f"{'bound, A = ' + format(amplitude, 'g'):<28} {str(place):>6} "
                  + " ".join(f"{c:>21}" for c in cells))


if __name__ == "__main__":
    main()

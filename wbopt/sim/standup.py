"""The hand-tuned stand-up from a chair (thesis §4.3's baseline): a port of the 4-state machine of
robotology's torqueBalancing stand-up demo (WBI-Toolbox-controllers, stateMachineStandUp.m and
initStateMachineStandUp.m), driving the momentum-based balance controller.

1. seated: balance on the thighs and the feet, references held (`t_seated` s);
2. lean: the CoM moves forward by `com_forward` (m) and the posture to the intermediate q_si
   (thesis Table 4.1), both by minimum-jerk over `t_lean` s; when the feet carry more than
   `switch_force` N in all (MuJoCo's contact forces, the demo's F/T sensors) the thighs are
   released: their normal-force bound ramps to 0 over `release_time` s, then they leave the
   contact set (t_switch);
3. feet: two-feet balance until each foot carries more than `foot_force` N and `t_feet` s passed;
4. rise: the CoM moves by `com_rise` (m) and the posture to the standing q_st, over `t_rise` s.
Constants are the demo's (facts in the project's reference notes), except that the postures
are the thesis' Table 4.1 keyframes.
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError

def minimum_jerk(a, b, duration: float, t: float):
    """Position, velocity, acceleration of the quintic from a to b (rest to rest) at time t."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    tau = float(np.clip(t / duration, 0.0, 1.0))
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    ds = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / duration if 0 < tau < 1 else 0.0
    dds = (60 * tau - 180 * tau**2 + 120 * tau**3) / duration**2 if 0 < tau < 1 else 0.0
    return a + s * (b - a), ds * (b - a), dds * (b - a)


def release_step(controller, contacts, forces, weight: float, t: float, t_switch: float,
                 release_time: float) -> bool:
    """One control step of releasing `contacts` (their normal forces at t_switch: `forces`, N):
    each bound ramps from its own force to 0 over release_time; at the end they are removed.
    True once removed."""
    left = 1.0 - (t - t_switch) / release_time
    for c, force in zip(contacts, forces):
        if left <= 1e-9:  # t = i·dt is not exact in binary
            controller.remove(c)
        else:
            controller.release(c, left * max(force, 0.0) / weight)
    return left <= 1e-9


class StandUpStateMachine:
    """References for the balance controller per control step; switches its contacts."""

    def __init__(self, com_start, q_seated, q_intermediate, q_standing, seat_contacts, weight: float,
                 com_forward: float = 0.0867, com_rise=(0.03, 0.0, 0.17), t_seated: float = 3.0,
                 t_lean: float = 2.5, t_feet: float = 1.0, t_rise: float = 4.0, switch_force: float = 150.0,
                 foot_force: float = 110.0, release_time: float = 0.2):
        for key, value in (("t_seated", t_seated), ("t_lean", t_lean), ("t_rise", t_rise),
                           ("release_time", release_time), ("switch_force", switch_force)):
            if not (np.isfinite(value) and value > 0):
                raise ConfigError(f"standup.{key}", value, "must be finite and > 0")
        self.com_start = np.asarray(com_start, float)
        self.q = [np.asarray(x, float) for x in (q_seated, q_intermediate, q_standing)]
        self.seat_contacts, self.weight = list(seat_contacts), float(weight)
        self.com_lean = self.com_start + [com_forward, 0.0, 0.0]
        self.com_stand = self.com_lean + np.asarray(com_rise, float)
        self.t_seated, self.t_lean, self.t_feet, self.t_rise = t_seated, t_lean, t_feet, t_rise
        self.switch_force, self.foot_force, self.release_time = switch_force, foot_force, release_time
        self.state, self.entered = "seated", 0.0
        self.t_lean_start = None  # s
        self.t_switch = None      # s, when the thighs began to be released
        self.seat_force = None    # N, each seat contact's normal force at that moment
        self.log: list[tuple[float, str]] = [(0.0, "seated")]

    @property
    def risen(self) -> bool:
        """Whether the plan reached its last stage (on the feet, rising): what `not_standing` asks."""
        return self.state == "rise"

    def _enter(self, state: str, t: float) -> None:
        self.state, self.entered = state, t
        self.log.append((t, state))

    def __call__(self, t: float, foot_normals, seat_normals, controller):
        """(x_d, ẋ_d, ẍ_d) of the CoM and the posture q_j* at time t (s), given MuJoCo's normal
        forces (N) on the feet and on the seat contacts; releases and removes seat contacts."""
        feet, eps = float(np.sum(foot_normals)), 1e-9  # eps: t = i·dt is not exact in binary
        if self.state == "seated" and t >= self.t_seated - eps:
            self._enter("lean", t)
            self.t_lean_start = t
        elif self.state == "lean" and self.t_switch is None and feet > self.switch_force:
            self.t_switch, self.seat_force = t, np.asarray(seat_normals, float).copy()
        if self.t_switch is not None and any(c in controller.active for c in self.seat_contacts):
            if release_step(controller, self.seat_contacts, self.seat_force, self.weight, t, self.t_switch,
                            self.release_time):
                self._enter("feet", t)
        elif (self.state == "feet" and t - self.entered >= self.t_feet - eps
              and t - self.t_lean_start >= self.t_lean - eps and np.all(np.asarray(foot_normals) > self.foot_force)):
            self._enter("rise", t)
        return self._references(t)

    def _references(self, t: float):
        if self.state == "seated":
            return (self.com_start, np.zeros(3), np.zeros(3)), self.q[0]
        if self.state in ("lean", "feet"):
            com = minimum_jerk(self.com_start, self.com_lean, self.t_lean, t - self.t_lean_start)
            return com, minimum_jerk(self.q[0], self.q[1], self.t_lean, t - self.t_lean_start)[0]
        com = minimum_jerk(self.com_lean, self.com_stand, self.t_rise, t - self.entered)
        return com, minimum_jerk(self.q[1], self.q[2], self.t_rise, t - self.entered)[0]

"""The super-twisting law of the paper, eqs. (12)-(13), written in Python: the built-in `stsmc`
as a Python law would write it, per channel

    u1 = -k1 sign(s) |s|^(1/2) - k2 s + sigma,   d sigma/dt = -k3 sign(s) - k4 s

It gives the built-in law's log to the bit (tests/sim/python_law_test.cpp), which is what shows
that a Python law is given what a built-in one is.
"""
import math


def sign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


class Stsmc:
    output = "u1"  # eq. (11) turns u1 into the command, as for the built-in laws

    def __init__(self, k=(0.05, 0.1, 0.004, 0.005)):
        self.k = [float(x) for x in k]
        self.sigma = [0.0, 0.0]  # the log's sigma columns

    def update(self, x):
        k1, k2 = self.k[0], self.k[1]
        return [-k1 * sign(s) * math.sqrt(abs(s)) - k2 * s + self.sigma[i]
                for i, s in enumerate(x.s)]

    def advance(self, x):
        # after a period whose command no limit cut (anti-windup), by forward Euler
        k3, k4 = self.k[2], self.k[3]
        for i, s in enumerate(x.s):
            self.sigma[i] += x.period * (-k3 * sign(s) - k4 * s)

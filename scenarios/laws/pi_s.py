"""A linear law of s for the study beside STSMC and SMC: proportional-integral on the sliding
variable, per channel

    u1 = -kp s + sigma,   d sigma/dt = -ki s

STSMC without its two discontinuous terms (k1, k3 = 0), so what the study measures is what
the super-twisting terms buy. With s' = u1, s follows s'' + kp s' + ki s = 0.
"""


class PiS:
    output = "u1"

    def __init__(self, kp=0.1, ki=0.005):
        self.kp, self.ki = float(kp), float(ki)
        self.sigma = [0.0, 0.0]

    def update(self, x):
        return [-self.kp * s + self.sigma[i] for i, s in enumerate(x.s)]

    def advance(self, x):
        for i, s in enumerate(x.s):
            self.sigma[i] -= x.period * self.ki * s

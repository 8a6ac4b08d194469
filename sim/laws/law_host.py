"""The host of a control law written in Python: twistbench runs it, one process per run, as
`python -B -c <this file> FD`, and talks to it over the socket FD.

Each message is a 4-byte little-endian length and that many bytes. twistbench sends
  b"I" + JSON {"module", "class", "params"}   import the module, make the class with the params
  b"U" + advance (1 byte) + 27 doubles        a period: first advance the law after the last
                                              period (when its command was not limited), then
                                              read its sigma and call update
and this answers
  b"K" + kind (1 byte: 0 u1, 1 command)       the law is made
  b"R" + 4 doubles (sigma, then the output)   the period's answer
  b"E" + the traceback                        the law raised or broke the contract; the run fails
The law's own printing goes to twistbench's standard error. The contract is docs/python_laws.md.
"""
import importlib.util
import json
import math
import os
import socket
import struct
import sys
import traceback
from collections import namedtuple

Pose = namedtuple("Pose", "x y theta")
Reference = namedtuple("Reference", "x y theta v w")
Twist = namedtuple("Twist", "v w")

UPDATE = struct.Struct("<27d")
ANSWER = struct.Struct("<4d")
KINDS = {"u1": 0, "command": 1}


class Period:
    """What a law is given each period (SI units, angles in radians)."""

    __slots__ = ("t", "period", "e", "s", "integral", "ke", "d", "Lh", "phi", "gamma",
                 "theta_e", "A", "robot", "reference", "command")

    def __init__(self, x):
        self.t, self.period = x[0], x[1]
        self.e, self.s, self.integral = (x[2], x[3]), (x[4], x[5]), (x[6], x[7])
        self.ke, self.d = (x[8], x[9]), x[10]
        self.Lh, self.phi, self.gamma, self.theta_e = x[11], x[12], x[13], x[14]
        self.A = (x[15], x[16])
        self.robot = Pose(x[17], x[18], x[19])
        self.reference = Reference(x[20], x[21], x[22], x[23], x[24])
        self.command = Twist(x[25], x[26])


def pair(value, what):
    """Two finite floats, or a ValueError naming `what`."""
    try:
        a, b = value
        a, b = float(a), float(b)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be two numbers (got {value!r})") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise ValueError(f"{what} must be finite (got {value!r})")
    return a, b


def make(spec):
    """The law: the module imported from its file, its class made with the params."""
    path = spec["module"]
    sys.path.insert(0, os.path.dirname(path))
    name = os.path.splitext(os.path.basename(path))[0]
    module_spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[name] = module
    module_spec.loader.exec_module(module)
    cls = getattr(module, spec["class"], None)
    if cls is None:
        raise AttributeError(f"{os.path.basename(path)} has no class {spec['class']}")
    law = cls(**spec["params"])
    kind = getattr(law, "output", "u1")
    if kind not in KINDS:
        raise ValueError(f"{spec['class']}.output must be 'u1' or 'command' (got {kind!r})")
    if not callable(getattr(law, "update", None)):
        raise TypeError(f"{spec['class']} has no update(period) method")
    return law, KINDS[kind]


def main():
    sock = socket.socket(fileno=int(sys.argv[1]))
    reader, writer = sock.makefile("rb"), sock.makefile("wb")

    def send(payload):
        writer.write(struct.pack("<I", len(payload)) + payload)
        writer.flush()

    law, name, last = None, "", None
    while True:
        head = reader.read(4)
        if len(head) < 4:
            return  # twistbench closed the socket: the run is over
        size = struct.unpack("<I", head)[0]
        message = reader.read(size)
        if len(message) < size:
            return
        try:
            if message[:1] == b"I":
                spec = json.loads(message[1:].decode())
                name = spec["class"]
                law, kind = make(spec)
                send(b"K" + bytes([kind]))
            else:
                if message[1] and last is not None and hasattr(law, "advance"):
                    law.advance(last)
                last = Period(UPDATE.unpack_from(message, 2))
                sigma = pair(getattr(law, "sigma", (0.0, 0.0)), f"{name}.sigma")
                out = pair(law.update(last), f"{name}.update's result")
                send(b"R" + ANSWER.pack(sigma[0], sigma[1], out[0], out[1]))
        except BaseException:  # noqa: B036 (the law's SystemExit too ends the run, reported)
            send(b"E" + traceback.format_exc().encode(errors="replace"))
            return


main()

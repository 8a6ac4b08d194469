#!/usr/bin/env python3
"""Writes the Pioneer 3-DX render mesh (Wavefront OBJ + MTL) at the dimensions of the model file.

    tools/make_pioneer_mesh.py [--model models/pioneer3dx.yaml] [--out-dir models]

Output: <out-dir>/pioneer3dx.obj and pioneer3dx.mtl. Standard library only (any python3).

Frame: the robot frame R of sim/bullet/bullet_robot.cpp: x forward, y left, z up, origin at the
axle centre on the floor; metres. One OBJ object (an assimp node) per part:
  chassis      lower body (red, with wheel wells), sonar rings, top plate (black) with a light
               triangle pointing forward
  wheel_right  tyre + hub, centre (0, -track/2, wheel_radius), axis along y
  wheel_left   tyre + hub, centre (0, +track/2, wheel_radius)
  caster       caster wheel + fork, contact point (-(swivel + trail), 0, 0)
The chassis bounds are the Bullet collision box: footprint 0.210 m ahead of the axle (ARIA
p3dx.p, the constant bullet_robot.cpp uses) and body_length_m - 0.210 behind, body_width_m wide,
body_height_m tall centred at com_height_m. The tyres are wheel_width_m wide with rounded edges.
"""

import argparse
import math
import os
import sys

# footprint ahead of the axle, m: ARIA p3dx.p, the same constant as bullet_robot.cpp
FRONT_OF_AXLE_M = 0.210
SEGMENTS = 48          # facets around a drive wheel
CASTER_SEGMENTS = 24   # facets around the caster wheel

MATERIALS = {
    # name: (diffuse rgb, specular rgb, shininess)
    "body_red": ((0.70, 0.06, 0.05), (0.25, 0.25, 0.25), 40.0),
    "top_plate": ((0.10, 0.10, 0.11), (0.20, 0.20, 0.20), 20.0),
    "top_marking": ((0.78, 0.78, 0.74), (0.10, 0.10, 0.10), 10.0),
    "sonar": ((0.78, 0.60, 0.18), (0.40, 0.40, 0.30), 60.0),
    "tyre": ((0.07, 0.07, 0.07), (0.05, 0.05, 0.05), 8.0),
    "hub": ((0.72, 0.72, 0.70), (0.50, 0.50, 0.50), 60.0),
    "caster_tyre": ((0.15, 0.15, 0.16), (0.05, 0.05, 0.05), 8.0),
    "caster_fork": ((0.45, 0.45, 0.47), (0.40, 0.40, 0.40), 50.0),
}

REQUIRED_KEYS = ["wheel_radius_m", "track_m", "wheel_width_m", "caster_wheel_radius_m",
                 "caster_swivel_behind_axle_m", "caster_trail_m", "com_height_m",
                 "body_length_m", "body_width_m", "body_height_m"]


def read_model(path):
    """Top-level `key: number` pairs of the flat model YAML (comments dropped)."""
    values = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.split("#", 1)[0].rstrip()
            if not line or line[0].isspace() or ":" not in line:
                continue
            key, value = (s.strip() for s in line.split(":", 1))
            try:
                values[key] = float(value)
            except ValueError:
                pass
    missing = [k for k in REQUIRED_KEYS if k not in values]
    if missing:
        raise SystemExit(f"{path}: missing {', '.join(missing)}")
    return values


class Part:
    """Triangles of one material: vertex positions and normals, faces as index triples."""

    def __init__(self, material):
        self.material = material
        self.positions = []
        self.normals = []
        self.faces = []  # (i, j, k) into positions and normals, counter-clockwise from outside

    def vertex(self, p, n):
        length = math.sqrt(sum(c * c for c in n)) or 1.0
        self.positions.append(tuple(p))
        self.normals.append(tuple(c / length for c in n))
        return len(self.positions) - 1

    def quad(self, a, b, c, d):
        self.faces.append((a, b, c))
        self.faces.append((a, c, d))


def extrude(part, polygon, z0, z1, top=True, bottom=True):
    """Prism over a convex counter-clockwise polygon [(x, y)] from z0 to z1, flat-shaded."""
    n = len(polygon)
    for i in range(n):
        (xa, ya), (xb, yb) = polygon[i], polygon[(i + 1) % n]
        normal = (yb - ya, -(xb - xa), 0.0)
        a = part.vertex((xa, ya, z0), normal)
        b = part.vertex((xb, yb, z0), normal)
        c = part.vertex((xb, yb, z1), normal)
        d = part.vertex((xa, ya, z1), normal)
        part.quad(a, b, c, d)
    if top:
        ids = [part.vertex((x, y, z1), (0, 0, 1)) for x, y in polygon]
        for i in range(1, n - 1):
            part.faces.append((ids[0], ids[i], ids[i + 1]))
    if bottom:
        ids = [part.vertex((x, y, z0), (0, 0, -1)) for x, y in polygon]
        for i in range(1, n - 1):
            part.faces.append((ids[0], ids[i + 1], ids[i]))


def box(part, x0, x1, y0, y1, z0, z1):
    extrude(part, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], z0, z1)


def chamfered_rect(x0, x1, y0, y1, front_chamfer, rear_chamfer):
    """Counter-clockwise rectangle with its front (+x) and rear (-x) corners cut at 45 deg."""
    f, r = front_chamfer, rear_chamfer
    pts = [(x0 + r, y0), (x1 - f, y0), (x1, y0 + f), (x1, y1 - f), (x1 - f, y1), (x0 + r, y1),
           (x0, y1 - r), (x0, y0 + r)]
    # drop repeated points where a chamfer is zero
    out = []
    for p in pts:
        if not out or abs(p[0] - out[-1][0]) + abs(p[1] - out[-1][1]) > 1e-12:
            out.append(p)
    return out


def revolve(part, profile, centre, segments):
    """Surface of revolution about the y axis through `centre`.

    profile: [(rho, a, n_rho, n_a)]: radius from the axis, axial offset along y, and the
    outward normal in the (rho, a) plane. Consecutive profile points form one smooth strip.
    """
    cx, cy, cz = centre
    rings = []
    for k in range(segments + 1):
        t = 2.0 * math.pi * (k % segments) / segments
        c, s = math.cos(t), math.sin(t)
        ring = []
        for rho, a, nr, na in profile:
            p = (cx + rho * c, cy + a, cz + rho * s)
            ring.append(part.vertex(p, (nr * c, na, nr * s)))
        rings.append(ring)
    for k in range(segments):
        r0, r1 = rings[k], rings[k + 1]
        for j in range(len(profile) - 1):
            part.quad(r0[j], r0[j + 1], r1[j + 1], r1[j])


def arc(rho_c, a_c, radius, t0_deg, t1_deg, steps):
    """Profile points on a circular arc in the (rho, a) plane, normals pointing away from its centre."""
    pts = []
    for i in range(steps + 1):
        t = math.radians(t0_deg + (t1_deg - t0_deg) * i / steps)
        nr, na = math.cos(t), math.sin(t)
        pts.append((rho_c + radius * nr, a_c + radius * na, nr, na))
    return pts


def wheel(centre, radius, width, inner_radius, edge, tyre_material, hub_material, segments):
    """A tyre with rounded edges on a recessed hub, axis along y; returns [Part]."""
    tyre, hub = Part(tyre_material), Part(hub_material)
    h = 0.5 * width
    recess = min(0.004, 0.2 * h)
    # tyre: outer (-a) face, rounded shoulder, tread, rounded shoulder, inner (+a) face
    profile = [(inner_radius, -h, 0.0, -1.0)]
    profile += arc(radius - edge, -h + edge, edge, -90.0, 0.0, 6)
    profile += arc(radius - edge, h - edge, edge, 0.0, 90.0, 6)
    profile += [(inner_radius, h, 0.0, 1.0)]
    revolve(tyre, profile, centre, segments)
    # tyre bore: the step from the tyre faces down to the recessed hub faces
    for sign in (-1.0, 1.0):
        revolve(tyre, [(inner_radius, sign * h, -1.0, 0.0),
                       (inner_radius, sign * (h - recess), -1.0, 0.0)], centre, segments)
    # hub: a disc on each side and a cap over the axle
    cap_r = 0.3 * inner_radius
    for sign in (-1.0, 1.0):
        a = sign * (h - recess)
        a_cap = a + sign * 0.5 * recess
        revolve(hub, [(cap_r, a, 0.0, sign), (inner_radius, a, 0.0, sign)], centre, segments)
        revolve(hub, [(cap_r, a_cap, 1.0, 0.0), (cap_r, a, 1.0, 0.0)], centre, segments)
        revolve(hub, [(0.0, a_cap, 0.0, sign), (cap_r, a_cap, 0.0, sign)], centre, segments)
    # faces wind counter-clockwise seen from outside (build() fixes any the revolve got wrong)
    return [tyre, hub]


def orient_by_normals(part, first_face):
    """Makes each face's winding agree with its vertex normals (counter-clockwise from outside)."""
    for f in range(first_face, len(part.faces)):
        i, j, k = part.faces[f]
        p = [part.positions[v] for v in (i, j, k)]
        u = [p[1][m] - p[0][m] for m in range(3)]
        v = [p[2][m] - p[0][m] for m in range(3)]
        n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        ref = [part.normals[i][m] + part.normals[j][m] + part.normals[k][m] for m in range(3)]
        if sum(n[m] * ref[m] for m in range(3)) < 0.0:
            part.faces[f] = (i, k, j)


def drop_degenerate(part):
    """Removes zero-area triangles (the revolve's rings collapse at rho = 0)."""
    keep = []
    for i, j, k in part.faces:
        p = [part.positions[v] for v in (i, j, k)]
        u = [p[1][m] - p[0][m] for m in range(3)]
        v = [p[2][m] - p[0][m] for m in range(3)]
        n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        if sum(c * c for c in n) > 1e-20:
            keep.append((i, j, k))
    part.faces = keep


def build(m):
    """The robot's parts: {object name: [Part]} in the robot frame, metres."""
    r = m["wheel_radius_m"]
    half_track = 0.5 * m["track_m"]
    w = m["wheel_width_m"]
    front = FRONT_OF_AXLE_M
    rear = m["body_length_m"] - FRONT_OF_AXLE_M
    half_width = 0.5 * m["body_width_m"]
    z_bottom = m["com_height_m"] - 0.5 * m["body_height_m"]
    z_top = m["com_height_m"] + 0.5 * m["body_height_m"]

    # chassis: a black top plate over the whole footprint; under it a red body whose sides are
    # cut back between the wheels (wheel wells), with gold sonar rings at front and rear
    plate_t = 0.008
    z_body_top = z_top - plate_t
    well_clearance = 0.008
    narrow_half_width = half_track - 0.5 * w - well_clearance
    well_half_length = r + 0.012
    front_chamfer, rear_chamfer = 0.06, 0.045
    body, plate, sonar, marking = Part("body_red"), Part("top_plate"), Part("sonar"), Part("top_marking")
    marking_t = 0.001
    extrude(plate, chamfered_rect(-rear, front, -half_width, half_width, front_chamfer, rear_chamfer),
            z_body_top, z_top - marking_t)
    # a light triangle on the top plate pointing forward, so the heading shows from above
    extrude(marking, [(0.05, -0.06), (0.17, 0.0), (0.05, 0.06)], z_top - marking_t, z_top,
            bottom=False)
    box(body, -rear + 0.01, front - 0.01, -narrow_half_width, narrow_half_width, z_bottom, z_body_top)
    z_sonar0 = z_bottom + 0.45 * (z_body_top - z_bottom)
    z_sonar1 = z_bottom + 0.85 * (z_body_top - z_bottom)
    for x0, x1 in ((well_half_length, front), (-rear, -well_half_length)):
        outline = chamfered_rect(x0, x1, -half_width, half_width,
                                 front_chamfer if x1 == front else 0.0,
                                 rear_chamfer if x0 == -rear else 0.0)
        extrude(body, outline, z_bottom, z_sonar0, top=False)
        extrude(sonar, outline, z_sonar0, z_sonar1, top=False, bottom=False)
        extrude(body, outline, z_sonar1, z_body_top, bottom=False)

    parts = {"chassis": [body, sonar, plate, marking]}

    # drive wheels
    for name, y in (("wheel_right", -half_track), ("wheel_left", half_track)):
        parts[name] = wheel((0.0, y, r), r, w, 0.62 * r, 0.012, "tyre", "hub", SEGMENTS)

    # caster: a small wheel touching the floor at the trail behind the swivel, in a fork
    rc = m["caster_wheel_radius_m"]
    x_contact = -(m["caster_swivel_behind_axle_m"] + m["caster_trail_m"])
    caster_w = 0.025
    tyre, hub = wheel((x_contact, 0.0, rc), rc, caster_w, 0.55 * rc, 0.006, "caster_tyre",
                      "caster_fork", CASTER_SEGMENTS)
    fork = Part("caster_fork")
    x_swivel = -m["caster_swivel_behind_axle_m"]
    for sign in (-1.0, 1.0):
        y0 = sign * (0.5 * caster_w + 0.002)
        y1 = sign * (0.5 * caster_w + 0.006)
        box(fork, x_contact - 0.012, x_contact + 0.012, min(y0, y1), max(y0, y1), rc - 0.008,
            z_bottom + 0.004)
    box(fork, x_contact - 0.012, x_swivel + 0.012, -(0.5 * caster_w + 0.006), 0.5 * caster_w + 0.006,
        z_bottom - 0.002, z_bottom + 0.004)
    parts["caster"] = [tyre, hub, fork]

    for plist in parts.values():
        for p in plist:
            drop_degenerate(p)
            orient_by_normals(p, 0)
    return parts


def fmt(x):
    s = f"{x:.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write_atomically(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def main(argv):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default=os.path.join(root, "models", "pioneer3dx.yaml"))
    ap.add_argument("--out-dir", default=os.path.join(root, "models"))
    args = ap.parse_args(argv)

    model = read_model(args.model)
    parts = build(model)
    header = [
        "# Pioneer 3-DX render mesh, generated by tools/make_pioneer_mesh.py from",
        "# models/pioneer3dx.yaml: do not edit by hand, run the script again.",
        "# Robot frame: x forward, y left, z up, origin at the axle centre on the floor; metres.",
    ]
    obj = header + ["mtllib pioneer3dx.mtl"]
    base = 1
    triangles = 0
    for name, plist in parts.items():
        obj.append(f"o {name}")
        for p in plist:
            obj.extend(f"v {fmt(x)} {fmt(y)} {fmt(z)}" for x, y, z in p.positions)
            obj.extend(f"vn {fmt(x)} {fmt(y)} {fmt(z)}" for x, y, z in p.normals)
            obj.append(f"usemtl {p.material}")
            obj.extend("f " + " ".join(f"{base + v}//{base + v}" for v in face) for face in p.faces)
            base += len(p.positions)
            triangles += len(p.faces)
    mtl = header[:2] + [""]
    for name, (kd, ks, ns) in MATERIALS.items():
        mtl += [f"newmtl {name}", f"Ka {fmt(kd[0])} {fmt(kd[1])} {fmt(kd[2])}",
                f"Kd {fmt(kd[0])} {fmt(kd[1])} {fmt(kd[2])}",
                f"Ks {fmt(ks[0])} {fmt(ks[1])} {fmt(ks[2])}", f"Ns {fmt(ns)}", "d 1", "illum 2", ""]
    os.makedirs(args.out_dir, exist_ok=True)
    write_atomically(os.path.join(args.out_dir, "pioneer3dx.obj"), "\n".join(obj) + "\n")
    write_atomically(os.path.join(args.out_dir, "pioneer3dx.mtl"), "\n".join(mtl))
    print(f"wrote {args.out_dir}/pioneer3dx.obj ({triangles} triangles) and pioneer3dx.mtl")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

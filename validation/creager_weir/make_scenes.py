"""Writes the Creager weir's scenes (weir_050.toml, weir_133.toml with k-epsilon, and the same scenes
laminar, weir_050_laminar.toml, weir_133_laminar.toml: no [turbulence] table) from the WES crest points in
reference_data/spillway_wes_crest_profile_points.csv and the paper's Table 2 (seed section 7.3).
Run it again after changing either; evaluate.py checks that the scenes' weir is the one the CSV gives.

    /usr/bin/python3 validation/creager_weir/make_scenes.py
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent
REFERENCE = HERE.parents[1] / "reference_data" / "spillway_wes_crest_profile_points.csv"
HD, HP = 0.3, 0.4  # the design head and the weir height, m (section 7.3)
X_INLET = -4.0 * HP  # the inlet 4 Hp upstream of the crest apex (x = 0)
TOP = 1.2  # the domain's lid, m: above every free surface (Table 2's deepest d is 0.78)
ARC_STRIDE = 4  # the 29 arc points are 0.01 Hd apart: every 4th (0.012 m) keeps segments near 0.3 dr at dr = Hp / 10

# Table 2 (seed section 7.3): H/Hd, q (m^2/s), d (m), U (m/s), the length after the weir (m)
CASES = {
    "050": {"H_over_Hd": 0.5, "q": 0.115, "d": 0.547, "U": 0.21, "after": 1.0},
    "133": {"H_over_Hd": 1.33, "q": 0.560, "d": 0.78, "U": 0.72, "after": 2.6},
}


TURBULENCE = """# k-epsilon (Table 1) with the log-law wall function; the inlet imposes eq. (38)'s k and epsilon
[turbulence]
model = "k-epsilon"
"""
LAMINAR = """# laminar: the same scene without [turbulence] (the inlet still imposes eq. 38's u)
"""


def crest_points():
    """(x, y) of the weir surface in metres, bed at y = 0, apex at (0, Hp): the CSV's arcs (every
    ARC_STRIDE-th point and both ends) and its power-law points down to the bed, where the face
    X^1.85 = 2 Hd^0.85 Y meets y = 0 (x/Hd = (2 Hp / Hd)^(1/1.85))."""
    rows = [r for r in csv.reader(line for line in REFERENCE.open() if not line.startswith("#"))][1:]
    pts = [(float(x), float(y), seg) for x, y, seg in rows]
    arc = [p for p in pts if p[2] == "arc"]
    arc = [p for i, p in enumerate(arc) if i % ARC_STRIDE == 0 or i == len(arc) - 1]
    x_toe = (2.0 * HP / HD) ** (1.0 / 1.85)
    face = [p for p in pts if p[2] == "power-law" and p[0] < x_toe - 1e-9]
    out = [(x * HD, HP - y * HD) for x, y, _ in arc + face]
    out.append((x_toe * HD, 0.0))
    return out


def scene(tag: str, c: dict, turbulent: bool = True) -> str:
    x_out = c["after"]
    crest = crest_points()
    walls = [(X_INLET, 0.0), (crest[0][0], 0.0)] + crest + [(x_out, 0.0)]
    fmt = lambda pts: ", ".join(f"[{x:.6g}, {y:.6g}]" for x, y in pts)  # noqa: E731
    gauges = [round(X_INLET + 0.1 + 0.05 * i, 4) for i in range(int((x_out - X_INLET - 0.15) / 0.05) + 1)]
    x_toe = crest[-1][0]
    return f'''# The Creager (WES) weir of the seed paper (section 7.3), H/Hd = {c["H_over_Hd"]}: Table 2's inflow
# q = {c["q"]} m^2/s at depth d = {c["d"]} m (U = {c["U"]} m/s) through a log-law inlet (eqs 38-39)
# 4 Hp = {-X_INLET:g} m upstream of the crest apex (x = 0), Hd = {HD} m, Hp = {HP} m; the outlet p = 0
# {x_out} m downstream of the apex (Table 2). Written by make_scenes.py from
# reference_data/spillway_wes_crest_profile_points.csv: do not edit by hand.
title = "creager_weir_{tag}{"" if turbulent else "_laminar"}"

[numerics]
dr = 0.04
h_over_dr = 2.0

# the bed, the weir (vertical upstream face, the three arcs, the face y = Hp - Hd (x/Hd)^1.85 / 2
# down to the bed at x = {x_toe:.4f} m) and the apron; then the outlet, the lid and the inlet
[[boundary]]
name = "bed"
points = [{fmt(walls)}]

[[boundary]]
name = "outlet"
kind = "pressure"
condition = "constant"
pressure = 0.0
points = [[{x_out:g}, 0.0], [{x_out:g}, {TOP:g}]]

[[boundary]]
name = "lid"
points = [[{x_out:g}, {TOP:g}], [{X_INLET:g}, {TOP:g}]]

[[boundary]]
name = "inlet"
kind = "velocity"
profile = "log_law"
depth = {c["d"]}
# U over 1 s from rest (no impulsive start), then Table 2's; q = U d
speed = [[0.0, 0.0], [1.0, {c["U"]}]]
points = [[{X_INLET:g}, {TOP:g}], [{X_INLET:g}, 0.0]]

# at rest and hydrostatic up to d upstream of the weir (the paper's start); the lattice points
# inside the weir are dropped
[[fluid]]
name = "reservoir"
box = {{ min = [{X_INLET:g}, 0.0], max = [0.0, {c["d"]}] }}

[fluid_properties]
rho = 1000.0
nu = 1e-6
gravity = [0.0, -9.81]

[initial]
hydrostatic_level = {c["d"]}

{TURBULENCE if turbulent else LAMINAR}
[physical_bounds]
speed = 8.0
elevation = {TOP:g}

[time]
end = 10.0

[output]
interval = 0.1
probe_every_step = false
fields = ["velocity", "pressure", "kind", "free_surface"]

[[probe]]
name = "eta"
kind = "elevation"
x = [{", ".join(f"{g:g}" for g in gauges)}]
'''


if __name__ == "__main__":
    for tag, c in CASES.items():
        (HERE / f"weir_{tag}.toml").write_text(scene(tag, c))
        (HERE / f"weir_{tag}_laminar.toml").write_text(scene(tag, c, turbulent=False))
        print(f"wrote weir_{tag}.toml, weir_{tag}_laminar.toml")

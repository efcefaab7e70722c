#!/usr/bin/env python3
"""What an ideal force source between body and wheel could do on a road, and
how fast the suspension would then have to move (docs/control-results.md, point 5).

The net force on the body (spring + damper + actuator together) is set by a
linear law of the body's and the wheel's motion, with no actuator dynamics and
no flow limit:
    F_net = c_g * dz_u - c_sky * dz_s - k_ref * z_s        (groundhook reaction,
                                                            skyhook, a weak spring)
    m_s ddz_s = F_net,   m_u ddz_u = -F_net + b_t (dz_r - dz_u) + k_t (z_r - z_u)
For each (c_g, c_sky) it prints the RMS body acceleration and how often the
suspension speed |dz_s - dz_u| exceeds what the fully open valve passes at
zero load (0.334 m/s): the price in piston speed of each level of comfort.

Input: the run CSV of `hil sim --out` (columns t, z_r, dz_r: the road the wheel
sees, after the tyre filter when it is on), e.g.
    hil sim --config configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true \
            --set controller.mode=passive --out /tmp/iso_f.csv
    tools/feasibility/force_source_sweep.py /tmp/iso_f.csv
Table 1 masses and tyre; symplectic Euler at 10 sub-steps per row, road linear
between rows. Not part of the build: an independent sketch in plain Python.
"""
import csv
import math
import sys

M_S, M_U, K_T, B_T = 240.0, 45.0, 124600.0, 415.0
V_FLOW = 0.334  # m/s: gamma x_max sqrt(P_s) / (alpha A_p), 1 mm stroke
K_REF = 2000.0  # N/m: keeps the body from drifting (0.46 Hz on m_s)


def sweep(path):
    rows = list(csv.DictReader(open(path)))
    t = [float(r["t"]) for r in rows]
    zr = [float(r["z_r"]) for r in rows]
    dzr = [float(r["dz_r"]) for r in rows]
    dt = t[1] - t[0]
    sub = 10
    h = dt / sub
    print(f"{'c_g':>6} {'c_sky':>6} {'rms ddz_s':>10} {'rms susp v':>11} {'> 0.334 m/s':>12} {'max':>6}")
    for c_g in (0.0, 200.0, 400.0, 600.0, 800.0, 1200.0):
        for c_sky in (0.0, 1000.0):
            zs = vs = zu = vu = 0.0
            acc2 = 0.0
            speeds = []
            for k in range(len(rows) - 1):
                for i in range(sub):
                    a = i / sub
                    r = zr[k] + (zr[k + 1] - zr[k]) * a
                    dr = dzr[k] + (dzr[k + 1] - dzr[k]) * a
                    f_net = c_g * vu - c_sky * vs - K_REF * zs
                    az = f_net / M_S
                    au = (-f_net + B_T * (dr - vu) + K_T * (r - zu)) / M_U
                    vs += h * az
                    zs += h * vs
                    vu += h * au
                    zu += h * vu
                acc2 += az * az
                speeds.append(vs - vu)
            n = len(speeds)
            over = sum(1 for v in speeds if abs(v) > V_FLOW) / n
            rms_v = math.sqrt(sum(v * v for v in speeds) / n)
            print(f"{c_g:6.0f} {c_sky:6.0f} {math.sqrt(acc2 / n):10.3f} {rms_v:11.3f} {100 * over:11.1f}% "
                  f"{max(abs(v) for v in speeds):6.2f}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sweep(sys.argv[1])

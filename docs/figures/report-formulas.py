#!/usr/bin/env python3
"""The numbers of docs/kinematics.md section 7: the student report's printed FK and IK formulas
evaluated against pickplace's forward kinematics. Usage:
    python3 docs/figures/report-formulas.py [path/to/pickplace]   (default build/bin/pickplace)
Lengths in mm; theta_i read as q_i and as q_i + offset_i (the report does not say which)."""
import json
import subprocess
import sys
from math import acos, asin, atan, atan2, cos, pi, sin, sqrt

PICKPLACE = sys.argv[1] if len(sys.argv) > 1 else "build/bin/pickplace"
d1, a1, a2, a3, d4, d6 = 60, 0, 150, 70, 130, 90
OFFSET = [0, -pi / 2, -pi / 2, 0, pi / 2, 0]


def fk(q):
    out = subprocess.run([PICKPLACE, "fk", "--json"] + [repr(x) for x in q],
                         capture_output=True, text=True, check=True).stdout
    M = json.loads(out)["matrix"]
    return [[M[r][c] * (1000 if c == 3 else 1) for c in range(4)] for r in range(3)]


def printed_fk(th):
    c1, c2, c3, c4, c5, c6 = (cos(t) for t in th)
    s1, s2, s3, s4, s5, s6 = (sin(t) for t in th)
    return {
        "r11": c1 * ((c2*c3 - s2*s3) * (c4*c5*c6 - s4*s6) + (-c2*s3 - s2*c3) * s5*c6) + (-s1) * (-s4*c5*c6 - c4*s6),
        "r31": (-s2*c3 - c2*s3) * (c4*c5*c6 - s4*s6) + (s2*s3 - c2*c3) * s5*c6,
        "r13": c1 * (-(c2*c3 - s2*s3) * c4*s5 + (-c2*s3 - s2*c3) * c5) + (-s1) * (s4*s5),
        "r23": s1 * (-(c2*c3 - s2*s3) * c4*s5 + (-c2*s3 - s2*c3) * c5) + c1*s4*s5,
        "r22 printed": s1 * ((c2*c3 - s2*s3) * (c4*c5*c6 - s4*s6) + (-c2*s3 - s2*c3) * (-s5*s6)),
        "r22 corrected": s1 * ((c2*c3 - s2*s3) * (-c4*c5*s6 - s4*c6) + (-c2*s3 - s2*c3) * (-s5*s6)) + c1 * (s4*c5*s6 - c4*c6),
        "px (printed as r23)": c1 * ((s2*c3 + c2*s3) * (-c4*s5*d6 + a3) + (-s2*s3 + c2*c3) * (d6*c5 + d4) + (s2*a2 + a1)) - s1 * (s4*s5*d6),
        "pz (third line)": (c2*c3 - s2*s3) * (-c4*s5*d6 + a3) + (-c2*s3 - s2*c3) * (d6*c5 + d4) + (c2*a2 + d1) + c1 * (s4*s5*d6),
    }


def fk_report():
    for q in ([0.1, 0.1, 0.0193, 0.1193, 0, 0], [1, -0.5, 0.5, 0.66, -0.9, 1.5]):
        M = fk(q)
        true = {"r11": M[0][0], "r31": M[2][0], "r13": M[0][2], "r23": M[1][2],
                "r22 printed": M[1][1], "r22 corrected": M[1][1],
                "px (printed as r23)": M[0][3], "pz (third line)": M[2][3]}
        print(f"FK q = {q}")
        for name, th in (("theta = q", q), ("theta = q + offset", [a + b for a, b in zip(q, OFFSET)])):
            vals = printed_fk(th)
            print(f"  {name}:")
            for k, v in vals.items():
                print(f"    {k:22s} printed {v:11.4f}   FK {true[k]:11.4f}")


def ik_report():
    tests = [[-2.3939, -0.0103, -1.0029, 0.5358, -1.7353, 2.8887],
             [1.2946, -2.9416, -1.4016, -2.8515, -2.5313, 2.0323],
             [1.2241, -1.1492, 2.8288, -2.9252, -0.3849, -0.7442],
             [1.1230, 1.6194, 1.5276, -0.6772, 0.9769, -2.0660]]
    for n, q in enumerate(tests, 1):
        M = fk(q)
        nn, o, a, p = ([M[r][c] for r in range(3)] for c in range(4))
        q1, q2, q3, q4, q5, q6 = q
        c1, s1, c2, s2 = cos(q1), sin(q1), cos(q2), sin(q2)
        c23, s23 = cos(q2 + q3), sin(q2 + q3)
        k1 = -d6 * (c1 * a[0] + s1 * a[1]) + c1 * p[0] + s1 * p[1] - a1
        k2 = -d6 * a[2] + p[2] - d1
        K = (k1**2 + k2**2 + a2**2 - a3**2 - d4**2) / (2 * a2)
        phi = atan2(k2, k1)
        t2 = [asin(K / sqrt(k1**2 + k2**2)) - phi, pi - asin(K / sqrt(k1**2 + k2**2)) - phi]
        A, B = k1 - a2 * s2, k2 - a2 * c2
        X, Y = (a3 * A + d4 * B) / (a3**2 + d4**2), (a3 * B - d4 * A) / (a3**2 + d4**2)
        s5_printed = -a[2] * c23 + a[0] * (c1 * s2 + c1 * c2) + a[1] * (s1 * s2 + s1 * c2)
        s5_right = -(a[2] * c23 + s23 * (c1 * a[0] + s1 * a[1]))
        c4_printed = -(a[2] * s23 - a[0] * c1 * c23 - a[1] * s1 * c23) / cos(q5)
        s6_printed = -(o[2] * c23 + o[0] * c1 * s23 + o[1] * s1 * s23) / cos(q5)
        clamp = lambda v: max(-1.0, min(1.0, v))
        print(f"IK test {n}: q = {q}")
        print(f"  theta1 printed arctan {atan((p[1] - 90*a[1]) / (p[0] - 90*a[0])):.4f}   true {q1:.4f}")
        print(f"  theta2 printed (two)  {atan2(sin(t2[0]), cos(t2[0])):.4f} {atan2(sin(t2[1]), cos(t2[1])):.4f}   true {q2:.4f}")
        print(f"  X, Y printed {X:.4f} {Y:.4f}   sin, cos(q2+q3) {s23:.4f} {c23:.4f}")
        print(f"  theta3 printed asin {asin(clamp((a3*A - d4*B) / (a3**2 + d4**2))) - q2:.4f}"
              f" acos {acos(clamp((d4*A + a3*B) / (a3**2 + d4**2))) - q2:.4f}   true {q3:.4f}")
        print(f"  sin theta5 printed {s5_printed:.4f}  corrected {s5_right:.4f}   true {sin(q5):.4f}")
        print(f"  theta4 printed arccos {acos(clamp(c4_printed)):.4f}   true {q4:.4f}")
        print(f"  theta6 printed arcsin {asin(clamp(s6_printed)):.4f}   true {q6:.4f}")


def trajectory_report():
    # LSPB, 0 -> 1 in T = 1 s, tb = 0.2 s, at t = 0.9 s.
    T, tb, t = 1.0, 0.2, 0.9
    V = 1 / (T - tb)
    al = V / tb
    print(f"LSPB t = 0.9: printed {1 - al/2*T**2 - al/2*t**2 + al*T:.5f}, right {1 - al/2*(T - t)**2:.5f}")


if __name__ == "__main__":
    fk_report()
    ik_report()
    trajectory_report()

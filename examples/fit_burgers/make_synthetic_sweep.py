#!/usr/bin/env python3
"""Writes synthetic_pitch150.csv: the analytic Burger's sweep (thesis eqs 8.7-8.8) of pitch at
150 C with the parameters of thesis table 8.4 (Km 1231 Pa, Cm 721 Pa.s, Kk 24.8 Pa, Ck 11.85 Pa.s),
16 frequencies log-spaced 0.06-60 Hz, G' and G'' each multiplied by (1 + 0.02 N(0,1)), seed 1.
Run once: python3 make_synthetic_sweep.py  (the test input of `anode fit-burgers`)."""
import math
import random

km, cm, kk, ck = 1231.0, 721.0, 24.8, 11.85
rng = random.Random(1)
rows = []
for j in range(16):
    f = 0.06 * (60 / 0.06) ** (j / 15)
    w = 2 * math.pi * f
    d1 = 1 / km + kk / (kk * kk + w * w * ck * ck)
    d2 = 1 / (w * cm) + w * ck / (kk * kk + w * w * ck * ck)
    g1 = d1 / (d1 * d1 + d2 * d2) * (1 + 0.02 * rng.gauss(0, 1))
    g2 = d2 / (d1 * d1 + d2 * d2) * (1 + 0.02 * rng.gauss(0, 1))
    rows.append((f, g1, g2))
with open("synthetic_pitch150.csv", "w") as out:
    out.write("# Synthetic frequency sweep (not measured): Burger's model of pitch at 150 C, thesis table 8.4\n")
    out.write("# (Km 1231 Pa, Cm 721 Pa.s, Kk 24.8 Pa, Ck 11.85 Pa.s), 2 % Gaussian noise on G' and G'', seed 1.\n")
    out.write("# Written by examples/fit_burgers/make_synthetic_sweep.py.\n")
    out.write("material,temperature_C,frequency_Hz,G_storage_Pa,G_loss_Pa\n")
    for f, g1, g2 in rows:
        out.write(f"pitch,150,{f:.6g},{g1:.6g},{g2:.6g}\n")

#!/usr/bin/env python3
"""Builds `anode loop` datasets from the thesis reference tables (../shared/reference).

usage: python3 scripts/loop_reference_datasets.py REFERENCE_DIR OUT_DIR

Writes three dataset directories (measured.csv + dataset.json), see docs/validation/loop.md:
  pitch_table84/   |G*| of pitch at 135-150 C at 6 frequencies 0.06-60 Hz (the DSR sweep range,
                   thesis 4.3.4), computed from the Burger's parameters of table 8.4 (the sweeps
                   themselves are printed only as figures); stated uncertainty 5 % (assumed).
  dsr_points/      the two |G*| values at 60 Hz printed in chapter 7 (pitch, pitch + 30 wt% coke;
                   DEM results, not measurements), baseline = Burger's parameters of table 7.1.
  vbd_chapter5/    the two printed mono-fraction VBD values of chapter 5 (S1, S6).
No withheld value is used (the empty VBD cells of S2-S5 are skipped).
"""
import cmath, csv, json, math, os, sys

ref, out = sys.argv[1], sys.argv[2]


def rows(name):
    with open(os.path.join(ref, name)) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


def gstar(km, cm, kk, ck, f):
    w = 2 * math.pi * f
    d = 1 / km + 1 / (1j * w * cm) + 1 / (kk + 1j * w * ck)
    return abs(1 / d)


def write(name, header, table, meta, comment):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "measured.csv"), "w") as f:
        f.write("# " + comment + "\n")
        f.write(",".join(header) + "\n")
        for r in table:
            f.write(",".join("%.6g" % v if isinstance(v, float) else str(v) for v in r) + "\n")
    with open(os.path.join(d, "dataset.json"), "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")


# 1. Table 8.4 temperature sets.
burgers = [r for r in rows("burgers_parameters.csv") if r["material"] == "pitch" and r["source"] == "table_8.4"]
table = []
for r in burgers:
    t = float(r["temperature_C"])
    for k in range(6):
        f = 0.06 * 1000 ** (k / 5)
        table.append([f, t, gstar(float(r["Km_Pa"]), float(r["Cm_Pa_s"]), float(r["Kk_Pa"]), float(r["Ck_Pa_s"]), f)])
write("pitch_table84", ["frequency_Hz", "temperature_C", "G_star_Pa"], table, {
    "family": "rheology",
    "inputs": [{"column": "frequency_Hz", "quantity": "frequency", "unit": "Hz"},
               {"column": "temperature_C", "quantity": "temperature", "unit": "C"}],
    "outputs": [{"column": "G_star_Pa", "quantity": "complex_modulus", "unit": "Pa", "uncertainty": {"relative": 0.05}}],
    "calibratable": ["Km_Pa", "Cm_Pa_s", "Kk_Pa", "Ck_Pa_s"],
    "parameters": {"reference_temperature_C": 150},
    "effects": []}, "|G*| of pitch from the Burger's parameters of thesis table 8.4 (135-150 C), 0.06-60 Hz")

# 2. Chapter 7 points at 60 Hz (pitch and pitch + coke), Burger's parameters of table 7.1.
t71 = [r for r in rows("burgers_parameters.csv") if r["source"] == "table_7.1"][0]
pts = [r for r in rows("dsr_points.csv") if r["material"].startswith("pitch")]
write("dsr_points", ["frequency_Hz", "coke_wt_percent", "G_star_Pa"],
      [[float(r["frequency_Hz"]), float(r["coke_wt_percent"]), float(r["G_star_Pa"])] for r in pts], {
    "family": "rheology",
    "inputs": [{"column": "frequency_Hz", "quantity": "frequency", "unit": "Hz"},
               {"column": "coke_wt_percent", "quantity": "coke_content", "unit": "wt%"}],
    "outputs": [{"column": "G_star_Pa", "quantity": "complex_modulus", "unit": "Pa", "uncertainty": {"relative": 0.05}}],
    "calibratable": [],
    "parameters": {"Km_Pa": float(t71["Km_Pa"]), "Cm_Pa_s": float(t71["Cm_Pa_s"]), "Kk_Pa": float(t71["Kk_Pa"]),
                   "Ck_Pa_s": float(t71["Ck_Pa_s"]), "reference_temperature_C": 150},
    "effects": []}, "thesis ch7 DEM |G*| at 60 Hz (dsr_points.csv), pitch and pitch + 30 wt% coke (-30+50)")

# 3. Chapter 5 mono-fraction VBD (100 g samples).
v = [r for r in rows("vbd_chapter5.csv") if r["vbd_g_cm3"] != ""]
write("vbd_chapter5", ["sample", "w_4_6", "w_6_14", "sample_mass_g", "vbd_g_cm3"],
      [[r["sample"], float(r["w_4_6"]), float(r["w_6_14"]), 100.0, float(r["vbd_g_cm3"])] for r in v], {
    "family": "packing",
    "inputs": [{"column": "w_4_6", "quantity": "mass_fraction", "unit": "wt%", "diameter_mm": 4.0,
                "apparent_density_g_cm3": 1.377},
               {"column": "w_6_14", "quantity": "mass_fraction", "unit": "wt%", "diameter_mm": 2.2,
                "apparent_density_g_cm3": 1.532},
               {"column": "sample_mass_g", "quantity": "sample_mass", "unit": "g"}],
    "outputs": [{"column": "vbd_g_cm3", "quantity": "bulk_density", "unit": "g/cm3", "uncertainty": {"absolute": 0.005}}],
    "calibratable": ["residual_packing_density"],
    "parameters": {},
    "effects": []}, "thesis ch5 VBD of the two mono-fraction samples (vbd_chapter5.csv), 100 g, 37 mm cylinder")

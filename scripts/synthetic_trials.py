#!/usr/bin/env python3
"""Writes the SYNTHETIC trials of the six-fin example (examples/trials/paper_six_fins/plan/), from the
plan's own predictions: measured.csv (day 1: each fin the plan's predicted speed x 1.3 times a fin offset
of sd 6 %, 4 % trial scatter), measured_day2.csv (the same plan swum again: 4 % faster in warmer water,
3 % trial scatter, the water temperature and battery voltage per trial) and two of day 2's trials as
tracked videos (tracks/, Tracker's layout in cm: the fish released at rest, speeding up over ~4 s, its
body wobbling sideways at the tail-beat, 0.5 mm of tracking noise, 30 fps). Seeded: the files are the
same on every run. No lab's data: no per-trial data of the paper's robot were published."""
import csv
import math
import random
import sys
from pathlib import Path

here = Path(sys.argv[1] if len(sys.argv) > 1 else "examples/trials/paper_six_fins/plan")
random.seed(20261218)
with open(here / "plan.csv") as f:
    reader = csv.DictReader(f)
    plan_columns = reader.fieldnames
    plan_rows = list(reader)
offset = {fin: 1.3 * (1 + random.gauss(0, 0.06)) for fin in sorted({r["fin"] for r in plan_rows})}
with open(here / "measured.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=plan_columns, lineterminator="\n")
    w.writeheader()
    for row in plan_rows:
        row = dict(row)
        speed = float(row["predicted_speed_cm_s"]) / 100 * offset[row["fin"]] * (1 + random.gauss(0, 0.04))
        row["measured_time_s"] = f"{float(row['distance_m']) / speed:.2f}"
        row["measured_distance_m"] = row["distance_m"]
        row["notes"] = "synthetic"
        w.writerow(row)
day1 = {}
with open(here / "measured.csv") as f:
    for row in csv.DictReader(f):
        day1.setdefault(row["fin"], []).append(float(row["measured_distance_m"]) / float(row["measured_time_s"]))
mean = {fin: sum(v) / len(v) for fin, v in day1.items()}
tracked = {1: "tracks/trial01.csv", 8: "tracks/trial08.csv"}


def track(speed, settle_s, distance_m, path):
    duration = settle_s + distance_m / speed + 2.0
    with open(path, "w") as f:
        f.write("mass A\nt,x,y\n")
        for i in range(int(duration * 30)):
            t = i / 30
            along = speed * (t * t / 8.0 if t < 4.0 else t - 2.0)  # speeds up over 4 s
            across = 0.002 * math.sin(2 * math.pi * 0.9 * t)
            f.write(f"{t:.4f},{100 * (along + random.gauss(0, 5e-4)):.4f},"
                    f"{100 * (across + random.gauss(0, 5e-4)):.4f}\n")


rows = []
with open(here / "plan.csv") as f:
    reader = csv.DictReader(f)
    columns = reader.fieldnames + ["water_temperature_c", "battery_v", "track_file", "track_length_unit"]
    for row in reader:
        n = int(row["trial"])
        speed = mean[row["fin"]] * 1.04 * (1 + random.gauss(0, 0.03))
        row["water_temperature_c"] = f"{21.0 + 1.5 * (n - 1) / 29 + random.gauss(0, 0.1):.1f}"
        row["battery_v"] = f"{7.6 - 0.4 * (n - 1) / 29:.2f}"
        row["notes"] = "synthetic"
        if n in tracked:
            (here / "tracks").mkdir(exist_ok=True)
            track(speed, float(row["settle_s"]), float(row["distance_m"]), here / tracked[n])
            row["track_file"] = tracked[n]
            row["track_length_unit"] = "cm"
        else:
            row["measured_time_s"] = f"{float(row['distance_m']) / speed:.2f}"
            row["measured_distance_m"] = row["distance_m"]
            row["track_file"] = row["track_length_unit"] = ""
        rows.append(row)
with open(here / "measured_day2.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
    w.writeheader()
    w.writerows(rows)

"""finforge from Python: simulate, sweep, match, export and plan trials on the paper's fin.

Run from the repository root after the build:  PYTHONPATH=$PWD/build/python /usr/bin/python3 examples/python/quickstart.py
It writes into out/python/ and prints what it found.
"""
import pathlib

import finforge

out = pathlib.Path("out/python")
out.mkdir(parents=True, exist_ok=True)

fin = finforge.Design.from_file("examples/paper_fin.json")
run = finforge.simulate(fin, trajectory=True)  # the numbers of `finforge simulate --json`
print(f"paper fin: {run['steady_speed_cm_s']:.3f} cm/s steady, {len(run['trajectory']['time_s'])} frames")

sweep = finforge.sweep(fin, modulus_range="0.2GPa:3GPa:0.2GPa")
best = sweep["best"]
print(f"fastest of the sweep: E = {sweep['youngs_modulus_gpa'][best]:.1f} GPa, {sweep['speed_cm_s'][best]:.3f} cm/s")

match = finforge.materials.match(design=fin, top=1)["matches"][0]  # stiffness first
print(f"printable at the fin's K: {match['code']} at {match['printed_thickness_mm']:.2f} mm")

printable = finforge.materials.apply(fin, match["code"], keep_stiffness=True)
print(finforge.export(printable, out=out / "fin.3mf")["bodies"][0])

plan = finforge.trials.plan({"rgd8520": printable}, out=out / "trials", replicates=5)
print(f"trial plan: {len(plan['trials'])} trials; {finforge.trials.power(0.5)['replicates_per_fin']} per fin "
      "detect 0.5 cm/s at sd 0.3 cm/s")

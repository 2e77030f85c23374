"""The exhaustive check of the speed-ranked match (docs/results.md, "Printing what was evolved").

Simulates a design in every grade the loaded resins jet at every printable thickness from 0.6 to 3 mm
(0.05 mm steps, up to the thin-plate limit of 0.1 x the height) and prints the best, to compare with the
fin the match stage chose. Usage (the module built in build/python):
  PYTHONPATH=build/python /usr/bin/python3 scripts/printable_benchmark.py DESIGN.json CHOSEN.json FLX930,RGD835
"""

import json
import sys

import finforge


def main():
    design = json.load(open(sys.argv[1]))
    chosen = json.load(open(sys.argv[2]))
    resins = sys.argv[3].split(",")
    loaded = [r for r in resins]
    db_codes = [m["code"] for m in finforge.materials.match(modulus_gpa=1.0, top=1000, resins=loaded)["matches"]]
    height_mm = design["fin"]["height_cm"] * 10
    best = (0.0, None, None)
    runs = 0
    for code in db_codes:
        for k in range(12, 61):
            t = k * 0.05
            if t > 0.1 * height_mm + 1e-9:
                break
            d = json.loads(json.dumps(design))
            for key in ("youngs_modulus_gpa", "density_kg_m3", "poisson_ratio", "loss_factor"):
                d["fin"].pop(key, None)
            d["fin"]["material"] = code
            d["fin"]["thickness_mm"] = round(t, 2)
            v = finforge.simulate(d)["mean_speed_cm_s"]
            runs += 1
            if v > best[0]:
                best = (v, code, t)
    mine = finforge.simulate(chosen)["mean_speed_cm_s"]
    print(f"{runs} simulations over {len(db_codes)} grades; best {best[1]} at {best[2]:.2f} mm: {best[0]:.4f} cm/s")
    print(f"chosen {chosen['fin']['material']} at {chosen['fin']['thickness_mm']} mm: {mine:.4f} cm/s "
          f"({100 * (mine / best[0] - 1):+.2f} %)")


if __name__ == "__main__":
    main()

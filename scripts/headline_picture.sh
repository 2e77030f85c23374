#!/usr/bin/env bash
# Regenerates the README's headline picture from the default run: runs `finforge run`, screenshots its
# report.html in headless Chromium into docs/report.png, and records what the picture shows in
# docs/report.json (the chosen material, its thickness, the evolved best), which
# tests/cli/cli_run_test.cpp compares with a fresh default run, so a stale picture fails the suite.
#   scripts/headline_picture.sh [BINARY]   (default: build/finforge)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
binary=$(realpath "${1:-$root/build/finforge}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$binary" run --out "$work/run" --quiet >/dev/null
timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$work/profile" \
  --hide-scrollbars --window-size=1100,1400 --screenshot="$work/report.png" "file://$work/run/report.html" \
  >/dev/null 2>&1
/usr/bin/python3 - "$work/run" "$work/report.json" <<'PY'
import json, sys
run, out = sys.argv[1], sys.argv[2]
printable = json.load(open(f"{run}/match/printable_design.json"))
results = json.load(open(f"{run}/evolve/results.json"))
record = {
    "what": "docs/report.png is the top of report.html of `finforge run` (the embedded default); "
            "scripts/headline_picture.sh made both files",
    "chosen_material": printable["fin"]["material"],
    "printed_thickness_mm": round(printable["fin"]["thickness_mm"], 4),
    "evolved_best_cm_s": round(results["best"]["fitness_cm_s"], 4),
}
json.dump(record, open(out, "w"), indent=2)
open(out, "a").write("\n")
PY
mv "$work/report.png" "$root/docs/report.png"
mv "$work/report.json" "$root/docs/report.json"
echo "headline_picture: wrote docs/report.png and docs/report.json"

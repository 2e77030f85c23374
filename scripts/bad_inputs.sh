#!/usr/bin/env bash
# The hand-made bad inputs of issue "Nothing a user types or a disk does crashes finforge", run against a
# finforge binary and classified: refused (exit 2, one line on stderr), crash (a signal), hang (over 60 s),
# silent (exit 0: accepted), failed (another exit status), partial (an output left behind by a refusal),
# long (refused, but with a message over 2 100 bytes).
#   scripts/bad_inputs.sh BINARY [WORK_DIR]     prints one line per input, then the counts by class
# Nothing outside WORK_DIR is written (the output that is not a regular file is a fifo made there).
set -uo pipefail
bin=$(realpath "$1")
work=${2:-$(mktemp -d)}
root=$(cd "$(dirname "$0")/.." && pwd)
ex=$root/examples
mkdir -p "$work" && cd "$work" || exit 2
python3 -c "print('['*200000 + ']'*200000)" > deep_array.json
python3 -c "print('{\"a\":'*100000 + '1' + '}'*100000)" > deep_object.json
echo '{"fin": {"thickness_mm": 1e308}}' > huge_thickness.json
echo '{"fin": {"thickness_mm": 5e-324}}' > denormal_thickness.json
echo '{"body": {"surge_drag_coefficient": 0}}' > no_drag.json
echo '{"body": {"mass_kg": 1e308}}' > huge_mass.json
echo '{"fin": {"density_kg_m3": 1e-300}}' > denormal_density.json
echo '{"simulation": {"duration_s": 1e9}}' > endless.json
echo '{"water": {"density_kg_m3": 1e308}}' > dense_water.json
printf '\xEF\xBB\xBFtrial,block,fin,measured_time_s,measured_distance_m,notes\r\n' > bom.csv
echo '{"fin": {"segments": 3, "segments": 40}}' > duplicate_key.json
python3 -c "print('{\"fin\": {\"segments\": [' + ','.join(['1'] * 200000) + ']}}')" > huge_array.json
rm -f fifo_in.json && mkfifo fifo_in.json  # an input that would block a reader for ever
cp "$ex/trials/paper_six_fins/1_flx980.json" "$(printf 'x\001y.json')"  # a control character in a fin's name
mkdir -p user_folder && echo "the user's" > user_folder/report.html  # a folder finforge did not make
rm -f device_out && mkfifo device_out  # an output path that is not a regular file (never a real device)
"$bin" trials plan "$ex/printed_fin.json" --replicates 2 --out plan_dir >/dev/null 2>&1
declare -A counts
check() {  # check NAME OUTPUT_TO_BE_ABSENT COMMAND...
  local name=$1 output=$2; shift 2
  rm -rf out_* 2>/dev/null
  timeout 60 "$@" >stdout.txt 2>stderr.txt
  local rc=$? class
  if [ $rc -eq 124 ]; then class=hang
  elif [ $rc -gt 128 ]; then class=crash
  elif [ $rc -eq 0 ]; then class=silent
  elif [ $rc -eq 2 ] && [ "$(wc -l <stderr.txt)" -le 1 ] && [ "$(wc -c <stderr.txt)" -gt 2100 ]; then class=long
  elif [ $rc -eq 2 ] && [ "$(wc -l <stderr.txt)" -le 1 ]; then class=refused
  else class=failed; fi
  if [ "$class" != silent ] && [ -n "$output" ] && [ -e "$output" ]; then class=partial; fi
  counts[$class]=$(( ${counts[$class]:-0} + 1 ))
  printf '%-8s %-28s rc=%-3s %s\n' "$class" "$name" "$rc" "$(head -c 150 stderr.txt | tr '\n' ' ')"
}
check deep-array "" "$bin" simulate deep_array.json
check deep-object "" "$bin" simulate deep_object.json
check deep-experiment "" "$bin" evolve deep_array.json --out out_deep
check huge-thickness "" "$bin" simulate huge_thickness.json
check denormal-thickness "" "$bin" simulate denormal_thickness.json
check thickness-flag-denormal "" "$bin" simulate --thickness 5e-324m
check thickness-flag-huge "" "$bin" simulate --thickness 1e308m --json
check dt-denormal "" "$bin" simulate --dt 5e-324s
check dt-tiny "" "$bin" simulate --dt 1e-12s
check duration-huge "" "$bin" simulate --duration 1e9s
check no-drag "" "$bin" simulate no_drag.json
check huge-mass "" "$bin" simulate huge_mass.json
check denormal-density "" "$bin" simulate denormal_density.json
check endless-file "" "$bin" simulate endless.json
check dense-water "" "$bin" simulate dense_water.json
check evolve-runs-0 out_e "$bin" evolve "$ex/quick.json" --out out_e --runs 0 --quiet
check evolve-population-0 out_e "$bin" evolve "$ex/quick.json" --out out_e --population 0 --quiet
check evolve-generations-neg out_e "$bin" evolve "$ex/quick.json" --out out_e --generations -1 --quiet
check evolve-seed-neg out_e "$bin" evolve "$ex/quick.json" --out out_e --seed -1 --quiet
check evolve-absurd out_e "$bin" evolve "$ex/quick.json" --out out_e --runs 100000 --population 100000 --quiet
check trials-replicates-0 out_t "$bin" trials plan "$ex/trials/paper_six_fins/1_flx980.json" --replicates 0 --out out_t
check trials-power-tiny "" "$bin" trials power --difference 1e-300cm/s --sd 0.3cm/s
check modulus-empty "" "$bin" materials match --modulus "" --design "$ex/paper_fin.json"
check trajectory-fifo "" sh -c "'$bin' simulate --duration 1s --trajectory device_out; rc=\$?; test -p device_out || exit 0; exit \$rc"
check stdout-full "" sh -c "'$bin' simulate --duration 1s --json > /dev/full"
check unknown-flag "" "$bin" simulate --bogus
check export-huge out_x.stl "$bin" export huge_thickness.json --format stl --force --out out_x.stl
check sheet-bom-crlf-header "" "$bin" trials analyze plan_dir/plan.json bom.csv --out out_a
check out-is-a-file "" sh -c "touch out_f && '$bin' evolve '$ex/quick.json' --out out_f --quiet"
# The outside battery's classes (issue "An outside battery of 15 540 cases").
check holes-30000 out_h.3mf "$bin" export "$ex/trials/paper_six_fins/1_flx980.json" --format 3mf --out out_h.3mf --holes "$(head -c 30000 /dev/zero | tr '\0' 2)x2mm@10mm"
check run-into-users-folder "" sh -c "'$bin' run --quiet --out user_folder; rc=\$?; grep -q \"the user's\" user_folder/report.html || exit 99; exit \$rc"
check evolve-into-users-folder "" sh -c "'$bin' evolve '$ex/quick.json' --quiet --out user_folder; rc=\$?; test -e user_folder/history.csv && exit 99; exit \$rc"
check export-over-its-input "" sh -c "cp '$ex/trials/paper_six_fins/1_flx980.json' out_in.json && '$bin' export out_in.json --format stl --out out_in.json"
check trajectory-over-its-input "" sh -c "cp '$ex/paper_fin.json' out_p.json && '$bin' simulate out_p.json --trajectory out_p.json"
check fifo-input "" "$bin" simulate fifo_in.json
check dev-zero-sheet out_z "$bin" trials analyze plan_dir/plan.json /dev/zero --out out_z
check duplicate-key "" "$bin" simulate duplicate_key.json
check sweep-absorbed-step "" "$bin" sweep --sweep-modulus 1GPa:2GPa:1e-300Pa
check sweep-overflow "" "$bin" sweep --sweep-modulus 1e300GPa:1e301GPa:1GPa
check bench-inf "" "$bin" bench --seconds inf
check threads-100000 out_e "$bin" evolve "$ex/quick.json" --out out_e --threads 100000 --quiet
check thickness-flag-empty "" "$bin" simulate --thickness ""
check huge-array "" "$bin" simulate huge_array.json
check name-control-char out_t "$bin" trials plan "$(printf 'x\001y.json')" --out out_t
printf '\n'
for c in refused silent crash hang failed partial long; do printf '%s: %s  ' "$c" "${counts[$c]:-0}"; done
printf '\n'

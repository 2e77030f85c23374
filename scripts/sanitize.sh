#!/usr/bin/env bash
# One sanitizer pass: builds at -O1 with warnings as errors into build-<pass>/ and runs the tests.
#   scripts/sanitize.sh address   AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer too) on the
#                                 suite, less the slicer, browser and full-pipeline tests (label external)
#   scripts/sanitize.sh thread    ThreadSanitizer on the threaded tests (label threads)
set -euo pipefail
cd "$(dirname "$0")/.."
pass=${1:?usage: scripts/sanitize.sh address|thread}
supp=$PWD/tests/sanitizers
case "$pass" in
  address)
    sanitize="address;undefined"
    targets=(finforge core_tests sim_tests sim_batch_tests optim_tests evolve_tests materials_tests export_tests
             trials_tests cli_tests fuzz_readers)
    select=(-LE "external|no_sanitizer")
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1
    export LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    ;;
  thread)
    sanitize="thread"
    targets=(core_tests sim_batch_tests optim_tests evolve_tests)
    select=(-L threads)
    export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp
    ;;
  *) echo "sanitize.sh: '$pass' is not a pass (expected address or thread)" >&2; exit 2 ;;
esac
cmake -S . -B "build-$pass" -DCMAKE_BUILD_TYPE=Debug -DFINFORGE_WERROR=ON "-DFINFORGE_SANITIZE=$sanitize" >/dev/null
cmake --build "build-$pass" -j2 --target "${targets[@]}"
cd "build-$pass"
# Newer kernels randomise mmap with more bits than GCC 12's TSan maps: run without ASLR there.
runner=()
if [ "$pass" = thread ] && setarch "$(uname -m)" -R true 2>/dev/null; then runner=(setarch "$(uname -m)" -R); fi
# Binaries left out of this pass leave a placeholder test behind (gtest_discover_tests): skip those.
"${runner[@]}" ctest --output-on-failure --no-tests=error -j2 "${select[@]}" -E "_NOT_BUILT$"
if [ "$pass" = address ]; then
  # The fuzzer at length: FUZZ_INPUTS mutated inputs per reader (seeded; a finding fails the pass). CI's
  # 20 000 take about 2.5 min under ASan here (100 000 took 12; FUZZ_INPUTS=100000 for a deeper run).
  for reader in design experiment pipeline checkpoint plan trial_csv database; do
    ./tests/fuzz/fuzz_readers "$reader" ../tests/fuzz/corpus "${FUZZ_INPUTS:-20000}" 2026 2>&1 | grep -v "^ODE Message\|^$"
  done
  # The judge over finforge's own files: a changed value must be refused or read differently.
  for reader in design experiment plan; do
    ./tests/fuzz/fuzz_readers "judge-$reader" ../tests/fuzz/corpus "${JUDGE_INPUTS:-5000}" 2026
  done
fi

#!/bin/sh
# run_libfuzzer.sh FUZZER SEED_DIR WORK_DIR SECONDS: fuzz for SECONDS from a fresh copy of SEED_DIR.
# run_libfuzzer.sh --no-clang: report the test skipped (CTest SKIP_RETURN_CODE 77).
if [ "$1" = "--no-clang" ]; then
  echo "skipped: no clang++ found at configure time (libFuzzer needs clang; scripts/install-deps.sh installs it)"
  exit 77
fi
fuzzer=$1 seeds=$2 work=$3 seconds=$4
rm -rf "$work" && mkdir -p "$work" || exit 1
cp "$seeds"/* "$work"/ || exit 1
# -timeout: one input slower than 10 s is a hang; -rss_limit_mb: a run past 2 GB is a failure. libFuzzer's
# own failure exit code is 77, CTest's skip: every failure exits 1 here. The input that failed is kept
# beside the corpus (artifact_prefix).
exec "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -error_exitcode=1 -timeout_exitcode=1 \
  -artifact_prefix="$work/../$(basename "$work")-" -print_final_stats=1 "$work"

#!/bin/sh
# Instructions per call (callgrind Ir, inclusive) of each bench_dynamics benchmark: a load-independent
# companion of its CPU times. Usage: bench/callgrind_dynamics.sh [build/bin/bench_dynamics] [robots...]
set -eu
bench=${1:-build/bin/bench_dynamics}
[ $# -gt 0 ] && shift
robots=${*:-thesis2link puma560 panda}
here=$(dirname "$0")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {  # benchmark name, function-name prefixes whose per-call counts add up to one iteration
  name=$1
  shift
  valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$bench" --benchmark_filter="^$name\$" \
    --benchmark_min_time=0.02 >/dev/null 2>&1
  python3 "$here/callgrind_per_call.py" "$out/cg" "$@" |
    awk -v name="$name" -F'\t' '{ split($3, a, " "); sum += a[2] } END { printf "%s\t%.0f\n", name, sum }'
}
for r in $robots; do
  run "rnea/$r" 'ntvarm::rnea('
  run "regressor/$r" 'ntvarm::regressor('
  run "filtered_regressor/$r" 'ntvarm::FilteredRegressor::update('
  run "crba/$r" 'ntvarm::inertia_matrix('
  run "kdl_rne/$r" 'KDL::ChainIdSolver_RNE::CartToJnt('
  run "kdl_mass/$r" 'KDL::ChainDynParam::JntToMass('
  if [ "$r" = panda ]; then
    run "mujoco_rne/$r" 'mj_kinematics' 'mj_comPos' 'mj_comVel' 'mj_rne'
    run "mujoco_mass/$r" 'mj_kinematics' 'mj_comPos' 'mj_crb' 'mj_fullM'
  fi
done

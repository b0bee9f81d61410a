#!/usr/bin/env bash
# Runs a plant_node and a controller_node in lockstep on a private DDS domain (loopback only) and plots the run.
#   scripts/run-scenario.sh NAME [--duration S] [--controller TYPE] [--frequency F] [--dt DT] [--domain D]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$root/build/bin"
name="${1:-default}"; shift || true
duration=10; controller=performance_adaptive; frequency=0.5; dt=0.002; domain=$(( ($$ % 200) + 20 ))
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --controller) controller="$2"; shift 2 ;;
    --frequency) frequency="$2"; shift 2 ;;
    --dt) dt="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    *) echo "run-scenario: unknown option $1" >&2; exit 2 ;;
  esac
done
run="$root/runs/$name-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$run"
echo "run-scenario: $run (controller $controller, q_d = 1 + sin(2 pi $frequency t), dt = $dt s, $duration s)"
"$bin/plant_node" --name plant --domain "$domain" --mode lockstep --dt "$dt" --duration "$duration" \
  --source controller --log "$run/plant.csv" --summary "$run/plant_summary.json" > "$run/plant.out" 2> >(sed 's/^/[plant] /' >&2) &
plant=$!
"$bin/controller_node" --name controller --domain "$domain" --mode lockstep --controller "$controller" \
  --trajectory sine --frequency "$frequency" --amplitude 1 --offset 1 --duration "$duration" \
  --log-commands "$run/commands.csv" > "$run/controller.out" 2> >(sed 's/^/[controller] /' >&2) &
controller_pid=$!
trap 'kill $plant $controller_pid 2>/dev/null || true' INT TERM
status=0
wait $plant || status=$?
wait $controller_pid || true
if [ $status -ne 0 ]; then echo "run-scenario: plant_node failed ($status)" >&2; exit $status; fi
/usr/bin/python3 "$root/scripts/plot_run.py" "$run" --reference "sine:$frequency" \
  --title "$controller, q_d = 1 + sin(2 pi $frequency t), dt = $dt s (Bullet plant over DDS, lockstep)"
/usr/bin/python3 - "$run" "$frequency" <<'PY'
import csv, json, math, os, sys
run, f = sys.argv[1], float(sys.argv[2])
rows = list(csv.DictReader(open(os.path.join(run, "plant.csv"))))
n = sum(1 for k in rows[0] if k.startswith("q_true"))
after = [r for r in rows if float(r["t"]) >= 2.0]
err = [max(abs(1 + math.sin(2 * math.pi * f * float(r["t"])) - float(r[f"q_true{j + 1}"])) for r in after) for j in range(n)]
rms_tau = [math.sqrt(sum(float(r[f"tau{j + 1}"]) ** 2 for r in rows) / len(rows)) for j in range(n)]
plant = json.load(open(os.path.join(run, "plant_summary.json")))
summary = {"max_abs_error_after_2s": err, "torque_rms": rms_tau, "steps": plant["steps"],
           "commands_applied": plant["commands_applied"], "missed_periods": plant["missed_periods"],
           "plot": os.path.join(run, "run.png")}
json.dump(summary, open(os.path.join(run, "summary.json"), "w"), indent=1)
print(json.dumps(summary, indent=1))
PY

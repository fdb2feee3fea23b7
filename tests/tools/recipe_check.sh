#!/usr/bin/env bash
# Builds a motionsets/ recipe from the shared data, validates and exports it,
# drives it with pen traces through `penmime run`, and checks the logs show
# every module named after the traces; with BEHAVIOUR=1 in the environment,
# also what the figure did (recipe_behaviour.py: speed, heading, standing
# drift, curves, back steps).
#   recipe_check.sh PENMIME RECIPE DATA TRACES_DIR TRACE:MODULE...
set -euo pipefail
penmime=$1 recipe=$2 data=$3 traces=$4
shift 4
if [ ! -d "$data" ]; then
  echo "skipped: no shared data in $data"
  exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$penmime" build "$recipe" --data "$data" -o "$work/set.pmset.sqlite"
"$penmime" set validate "$work/set.pmset.sqlite" | tail -1
"$penmime" export "$work/set.pmset.sqlite" -o "$work/set.pmpkg"
for check in "$@"; do
  trace=${check%%:*} module=${check#*:}
  "$penmime" run "$work/set.pmpkg" --pen "$traces/$trace.pen.csv" --log "$work/$trace.jsonl" >/dev/null
  if ! grep -q "\"module\":\"$module\"" "$work/$trace.jsonl"; then
    echo "$trace: the figure never did $module"
    exit 1
  fi
  echo "$trace: $module"
done
if [ "${BEHAVIOUR:-0}" = 1 ]; then
  for trace in slow_stroke hover_still curved_left_stroke toward_user; do
    "$penmime" run "$work/set.pmpkg" --pen "$traces/$trace.pen.csv" --log "$work/$trace.jsonl" >/dev/null
  done
  python3 "$(dirname "$0")/recipe_behaviour.py" "$work"
fi

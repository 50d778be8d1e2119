#!/usr/bin/env bash
# SIGINT, SIGTERM and SIGHUP end a run cleanly: exit 128 + signal, a summary with status
# "interrupted" and the signal's number, and a CSV of whole rows.
# Usage: test_signals.sh EX1_RANDOM WORK_DIR PYTHON
set -euo pipefail
app=$1
work=$2
python=$3
status=0
for sig in INT TERM HUP; do
  out="$work/$sig"
  rm -rf "$out"
  "$app" --steps 1000000000 --out "$out" >/dev/null 2>"$work.$sig.err" &
  pid=$!
  # Wait until the run has started writing, then signal it.
  for _ in $(seq 100); do [[ -s "$out/ex1_positions.csv" ]] && break; sleep 0.05; done
  kill -s "$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  number=$(kill -l "$sig")
  if [[ "$rc" -ne $((128 + number)) ]]; then echo "FAIL: SIG$sig gave exit $rc, expected $((128 + number))"; status=1; fi
  if ! grep -q "interrupted by SIG$sig" "$work.$sig.err"; then echo "FAIL: SIG$sig: no message"; status=1; fi
  if ! "$python" -c "import json,sys; s=json.load(open(sys.argv[1])); sys.exit(not (s['status'] == 'interrupted' and s['signal'] == $number))" "$out/summary.json"; then
    echo "FAIL: SIG$sig: summary.json does not say interrupted by signal $number"; status=1
  fi
  if [[ "$(tail -c 1 "$out/ex1_positions.csv" | od -An -c | tr -d ' ')" != '\n' ]]; then
    echo "FAIL: SIG$sig: the CSV ends inside a row"; status=1
  fi
done
exit $status

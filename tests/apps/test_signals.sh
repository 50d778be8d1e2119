#!/usr/bin/env bash
# SIGINT, SIGTERM and SIGHUP end a run cleanly: exit 128 + signal, a summary with status
# "interrupted" and the signal's number, and a CSV of whole rows. Also when the signal comes
# twice in quick succession (Ctrl-C pressed twice; repeated five times, since a race would show
# only now and then), when timeout(1) signals the whole process group, and when the system is
# large (a gas of 20000 molecules, whose blocks of events once ran for half a minute between
# two checks for a stop).
# Usage: test_signals.sh EX1_RANDOM BONUS3_GAS WORK_DIR PYTHON
set -euo pipefail
app=$1
gas=$2
work=$3
python=$4
status=0
mkdir -p "$work"

# check NAME RC EXPECTED_SIGNAL OUT ERR CSV: the exit code, the message, the summary, whole rows.
check() {
  local name=$1 rc=$2 sig=$3 out=$4 err=$5 csv=$6
  local number
  number=$(kill -l "$sig")
  if [[ "$rc" -ne $((128 + number)) ]]; then echo "FAIL: $name gave exit $rc, expected $((128 + number))"; status=1; fi
  if ! grep -q "interrupted by SIG$sig" "$err"; then echo "FAIL: $name: no message"; status=1; fi
  if ! "$python" -c "import json,sys; s=json.load(open(sys.argv[1])); sys.exit(not (s['status'] == 'interrupted' and s['signal'] == $number))" "$out/summary.json"; then
    echo "FAIL: $name: summary.json does not say interrupted by signal $number"; status=1
  fi
  if [[ "$(tail -c 1 "$out/$csv" | od -An -c | tr -d ' ')" != '\n' ]]; then
    echo "FAIL: $name: $csv ends inside a row"; status=1
  fi
}

# start OUT CSV COMMAND...: runs COMMAND in the background and waits until CSV exists (the
# set-up is over) and has bytes in it (for ex1: rows; the gas writes its first row only after
# a block of events, so there the file's creation is the sign).
start() {
  local out=$1 csv=$2
  shift 2
  rm -rf "$out"
  "$@" --out "$out" >/dev/null 2>"$out.err" &
  pid=$!
  for _ in $(seq 400); do [[ -e "$out/$csv" ]] && break; sleep 0.05; done
  for _ in $(seq 40); do [[ -s "$out/$csv" ]] && break; sleep 0.05; done
}

for sig in INT TERM HUP; do
  start "$work/$sig" ex1_positions.csv "$app" --steps 1000000000
  kill -s "$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  check "SIG$sig" "$rc" "$sig" "$work/$sig" "$work/$sig.err" ex1_positions.csv
done

for k in 1 2 3 4 5; do
  start "$work/twice$k" ex1_positions.csv "$app" --steps 1000000000
  kill -s TERM "$pid"
  kill -s TERM "$pid" 2>/dev/null || true
  rc=0
  wait "$pid" || rc=$?
  check "two SIGTERMs ($k)" "$rc" TERM "$work/twice$k" "$work/twice$k.err" ex1_positions.csv
done

# timeout(1) sends SIGTERM to its process group; --preserve-status passes on the app's exit code.
rm -rf "$work/group"
rc=0
timeout --preserve-status -s TERM 2 "$app" --steps 1000000000 --out "$work/group" >/dev/null 2>"$work/group.err" || rc=$?
check "timeout(1)" "$rc" TERM "$work/group" "$work/group.err" ex1_positions.csv

# A large gas stops within seconds of the signal: 20 s is far above the ~0.2 s a stop takes (a
# chunk of 2^17 events) and far below the half minute that one block took before.
start "$work/large" a_energy_pressure.csv "$gas" --particles 20000 --part a
sleep 1
kill -s TERM "$pid"
stopped=0
for _ in $(seq 200); do
  if ! kill -0 "$pid" 2>/dev/null; then stopped=1; break; fi
  sleep 0.1
done
if [[ "$stopped" -eq 0 ]]; then
  echo "FAIL: the gas of 20000 molecules still runs 20 s after SIGTERM"; status=1
  kill -s KILL "$pid" || true
fi
rc=0
wait "$pid" || rc=$?
[[ "$stopped" -eq 1 ]] && check "large gas" "$rc" TERM "$work/large" "$work/large.err" a_energy_pressure.csv
exit $status

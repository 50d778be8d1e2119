#!/usr/bin/env bash
# tools/plot.py end to end: each app writes a short run into a fresh folder, plot.py draws it, and
# every expected PNG must exist, be more than a blank image, and read back as a PNG of sane size.
# Also checks the exit codes: 1 for a folder that is not an app's output or lacks a CSV, 2 for bad
# arguments. Exits 77 (skipped) when /usr/bin/python3 has no matplotlib or numpy.
# Usage: test_plot.sh PLOT_PY EX1 EX2 EX3 EX4 WORK_DIR
set -euo pipefail

if [[ $# -ne 6 ]]; then
  echo "usage: $0 PLOT_PY EX1 EX2 EX3 EX4 WORK_DIR" >&2
  exit 2
fi
plot=$1 ex1=$2 ex2=$3 ex3=$4 ex4=$5 work=$6
python=/usr/bin/python3

if [[ ! -x $python ]] || ! $python -c "import matplotlib, numpy" 2>/dev/null; then
  echo "SKIP: $python is missing or has no matplotlib/numpy (Debian: apt-get install python3-matplotlib python3-numpy)"
  exit 77
fi

rm -rf "$work"
mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# check_pngs DIR NAME... : each DIR/NAME.png exists, is over 10 kB and reads back as an RGB(A)
# image of at least 400x300 pixels that is not one flat colour (one python for all of them).
check_pngs() {
  local dir=$1; shift
  local name files=()
  for name in "$@"; do
    local f="$dir/$name.png"
    if [[ ! -f $f ]]; then fail "$f was not written"; continue; fi
    local size
    size=$(stat -c %s "$f")
    if (( size < 10000 )); then fail "$f is only $size bytes"; continue; fi
    files+=("$f")
  done
  (( ${#files[@]} )) || return 0
  local bad
  bad=$($python - "${files[@]}" <<'PY'
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
bad = 0
for path in sys.argv[1:]:
    try:
        img = mpimg.imread(path, format="png")
    except Exception as error:
        print("%s: cannot be read as PNG: %s" % (path, error), file=sys.stderr)
        bad += 1
        continue
    h, w = img.shape[:2]
    ok = img.ndim == 3 and img.shape[2] in (3, 4) and 300 <= h <= 4000 and 400 <= w <= 4000 \
        and img[..., :3].std() > 0.01
    print("%s: %dx%d, %s" % (path, w, h, "ok" if ok else "NOT A SANE FIGURE"), file=sys.stderr)
    bad += 0 if ok else 1
print(bad)
PY
) || bad=1
  if [[ $bad != 0 ]]; then fail "$bad PNG(s) in $dir are not sane figures"; fi
}

# run_app NAME APP ARGS... : the app writes into $work/NAME.
run_app() {
  local name=$1 app=$2; shift 2
  if ! "$app" --out "$work/$name" "$@" >"$work/$name.log" 2>&1; then
    fail "$app $* failed:"; cat "$work/$name.log"; return 1
  fi
}

# draw NAME : plot.py on $work/NAME into $work/NAME/plots.
draw() {
  if ! "$plot" "$work/$1" --to "$work/$1/plots"; then fail "plot.py $work/$1 failed"; return 1; fi
}

run_app ex1 "$ex1" --steps 200 && draw ex1 && check_pngs "$work/ex1/plots" ex1_paths ex1_kinetic_energy
run_app ex2 "$ex2" --t-end 3 --sweep-periods 5 --decay-dts 0.001,0.01 && draw ex2 &&
  check_pngs "$work/ex2/plots" ex2_a_motion ex2_b_energy ex2_b_dt_sweep ex2_c_energy ex2_c_amplitude \
    ex2_c_decay_times ex2_d_length_omega ex2_d_angular_momentum
run_app ex3 "$ex3" --v0 7 && draw ex3 && check_pngs "$work/ex3/plots" ex3_energy ex3_vx_cm
run_app ex4 "$ex4" && draw ex4 &&
  check_pngs "$work/ex4/plots" ex4_a_energy ex4_a_vx_cm ex4_b_energy ex4_b_vx_cm ex4_c_energy ex4_c_vx_cm
# ex4's sweep of parts a and b (3 floors per speed leave mu untrusted: exit 3, its files whole).
if "$ex4" --out "$work/ex4_sweep" --sweep --surfaces 3 --sweep-v0 3,5 >"$work/ex4_sweep.log" 2>&1 || [[ $? -eq 3 ]]; then
  draw ex4_sweep && check_pngs "$work/ex4_sweep/plots" ex4_a_mu_vs_v0 ex4_b_mu_vs_v0
else
  fail "$ex4 --sweep failed:"; cat "$work/ex4_sweep.log"
fi

# PDF output: one file per figure, starting with the PDF magic.
if "$plot" "$work/ex3" --to "$work/ex3/pdf" --format pdf >/dev/null; then
  for f in ex3_energy ex3_vx_cm; do
    [[ $(head -c 5 "$work/ex3/pdf/$f.pdf" 2>/dev/null) == "%PDF-" ]] || fail "$work/ex3/pdf/$f.pdf is not a PDF"
  done
else
  fail "plot.py --format pdf failed"
fi

# expect_code CODE STDERR_REGEX ARGS... : plot.py exits with CODE and says something matching.
expect_code() {
  local code=$1 regex=$2; shift 2
  local got=0
  "$plot" "$@" >"$work/err.out" 2>"$work/err.txt" || got=$?
  if [[ $got -ne $code ]]; then fail "plot.py $* exited $got, expected $code"; fi
  if ! grep -Eq "$regex" "$work/err.txt"; then fail "plot.py $* stderr does not match '$regex':"; cat "$work/err.txt"; fi
}
mkdir -p "$work/empty" "$work/no_csv"
cp "$work/ex3/summary.json" "$work/no_csv/"
expect_code 1 "has no summary.json" "$work/empty"
expect_code 1 "is not a folder" "$work/does_not_exist"
expect_code 1 "missing ex3.csv" "$work/no_csv"
expect_code 2 "invalid choice: 'svg'" "$work/ex3" --format svg
expect_code 2 "required: OUT_DIR"

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all plot checks passed"

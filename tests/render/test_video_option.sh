#!/usr/bin/env bash
# The --video option end to end with ex3_micro: frames piped to ffmpeg give FILE.mp4 holding as
# many frames as summary.json reports and no frame folder; an ffmpeg that fails (a stand-in on
# PATH that exits 1 after reading a little) makes the run fail with its exit status and leaves
# neither FILE.mp4 nor FILE.mp4.partial; a name without .mp4 is refused (exit 2, nothing
# written). Exits 77 (skipped) without ffmpeg or ffprobe.
# Usage: test_video_option.sh EX3_MICRO WORK_DIR
set -euo pipefail

app=$1
work=$2

for tool in ffmpeg ffprobe python3; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not found"
    exit 77
  fi
done

rm -rf "$work"
mkdir -p "$work"
status=0
fail() { echo "FAIL: $*"; status=1; }

# 1. A whole video. (0.2 time units are too short to measure mu: exit 3, status untrusted, the
# files and the video whole.)
"$app" --v0 7 --t-end 0.2 --seeds 1 --size 320x180 --video "$work/run.mp4" --out "$work/out" || [[ $? -eq 3 ]]
[[ -f "$work/run.mp4" ]] || fail "no run.mp4"
[[ ! -e "$work/run.mp4.partial" ]] || fail "run.mp4.partial left behind"
[[ ! -e "$work/out/frames" ]] || fail "a frame folder was written with --video"
reported=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['frames']['frames'])" \
  "$work/out/summary.json")
counted=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
  -of default=noprint_wrappers=1:nokey=1 "$work/run.mp4")
size=$(ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=s=x:p=0 "$work/run.mp4")
echo "run.mp4: $counted frames (summary: $reported), $size"
[[ "$counted" == "$reported" && "$reported" -ge 24 ]] || fail "frames in the video $counted, summary $reported"
[[ "$size" == "320x180" ]] || fail "size $size, expected 320x180"

# 2. ffmpeg fails: the run fails too, and leaves no video.
mkdir -p "$work/bin"
printf '#!/bin/sh\nhead -c 1000 >/dev/null\nexit 1\n' > "$work/bin/ffmpeg"
chmod +x "$work/bin/ffmpeg"
set +e
PATH="$work/bin:$PATH" "$app" --v0 7 --t-end 0.2 --seeds 1 --size 320x180 --video "$work/fail.mp4" --out "$work/out2" \
  2> "$work/fail.err"
code=$?
set -e
cat "$work/fail.err"
[[ $code -ne 0 ]] || fail "the run with a failing ffmpeg exited 0"
grep -q "ffmpeg" "$work/fail.err" || fail "the error does not name ffmpeg"
[[ ! -e "$work/fail.mp4" && ! -e "$work/fail.mp4.partial" ]] || fail "a failed video left a file"

# 3. Not an .mp4 name: refused before anything is written.
set +e
"$app" --v0 7 --video "$work/run.avi" --out "$work/out3" 2> "$work/bad.err"
code=$?
set -e
cat "$work/bad.err"
[[ $code -eq 2 ]] || fail "exit $code for --video run.avi, expected 2"
grep -q "option --video: value '$work/run.avi' is not allowed" "$work/bad.err" || fail "unclear message"
[[ ! -e "$work/out3" ]] || fail "the refused run wrote $work/out3"

exit $status

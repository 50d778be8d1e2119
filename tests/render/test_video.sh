#!/usr/bin/env bash
# End-to-end test of tools/make_video.sh: 10 frames of 65 x 49 pixels (odd, so the even-size
# scaling is exercised) made with ffmpeg's test source, turned into a 10 fps MP4, which must hold
# 10 frames and last 1 s.  Exits 77, which ctest reports as skipped, without ffmpeg or ffprobe.
# Usage: test_video.sh MAKE_VIDEO_SCRIPT WORK_DIR
set -euo pipefail

make_video=$1
work_dir=$2

for tool in ffmpeg ffprobe; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not found, cannot test make_video.sh"
    exit 77
  fi
done

rm -rf "$work_dir"
mkdir -p "$work_dir/frames"
ffmpeg -hide_banner -loglevel error -f lavfi -i testsrc=size=65x49:rate=10 -frames:v 10 -start_number 0 \
  "$work_dir/frames/frame_%06d.png"

"$make_video" "$work_dir/frames" "$work_dir/out.mp4" 10

frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
  -of default=noprint_wrappers=1:nokey=1 "$work_dir/out.mp4")
duration=$(ffprobe -v error -show_entries format=duration -of default=noprint_wrappers=1:nokey=1 \
  "$work_dir/out.mp4")
size=$(ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=s=x:p=0 \
  "$work_dir/out.mp4")
echo "out.mp4: $frames frames, $duration s, $size"

status=0
if [[ "$frames" != "10" ]]; then echo "FAIL: expected 10 frames, got $frames"; status=1; fi
# 10 frames at 10 fps: 1 s, within one frame (0.1 s) for container rounding.
if ! awk -v d="$duration" 'BEGIN { exit !(d > 0.9 && d < 1.1) }'; then
  echo "FAIL: expected a duration of 1 s, got $duration s"; status=1
fi
if [[ "$size" != "64x48" ]]; then echo "FAIL: expected 64x48 after rounding to even, got $size"; status=1; fi

# Failure modes: an empty folder is an error with a message.
mkdir -p "$work_dir/empty"
if "$make_video" "$work_dir/empty" "$work_dir/empty.mp4" 2>/dev/null; then
  echo "FAIL: make_video.sh accepted a folder without frames"; status=1
fi
# A sequence with a gap (frame 4 missing: a lost frame, or two runs mixed) is refused, naming it.
mkdir -p "$work_dir/gap"
cp "$work_dir"/frames/frame_00000[0-9].png "$work_dir/gap/"
rm "$work_dir/gap/frame_000004.png"
if message=$("$make_video" "$work_dir/gap" "$work_dir/gap.mp4" 2>&1); then
  echo "FAIL: make_video.sh accepted a sequence with a gap"; status=1
elif [[ "$message" != *"first missing: frame_000004.png"* ]]; then
  echo "FAIL: the gap message does not name frame_000004.png: $message"; status=1
fi
if [[ -e "$work_dir/gap.mp4" ]]; then echo "FAIL: make_video.sh wrote a video of a sequence with a gap"; status=1; fi
exit $status

#!/usr/bin/env bash
# Turns FRAMES_DIR/frame_000000.png, frame_000001.png, ... (as FrameSink writes them) into an
# H.264 MP4 that common players accept: yuv420p, even width and height.
# Usage: tools/make_video.sh FRAMES_DIR OUT.mp4 [FPS]     FPS defaults to 30 frames per second.
set -euo pipefail

if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 FRAMES_DIR OUT.mp4 [FPS]" >&2
  exit 1
fi
frames_dir=$1
output=$2
fps=${3:-30}

if ! command -v ffmpeg >/dev/null 2>&1; then
  echo "make_video: ffmpeg not found; install it (Debian: apt-get install ffmpeg)" >&2
  exit 1
fi
if [[ ! "$fps" =~ ^[0-9]+([.][0-9]+)?$ ]] || [[ "$fps" =~ ^0+([.]0+)?$ ]]; then
  echo "make_video: FPS must be a positive number, got '$fps'" >&2
  exit 1
fi
if [[ ! -d "$frames_dir" ]]; then
  echo "make_video: '$frames_dir' is not a directory" >&2
  exit 1
fi
frame_count=$(find "$frames_dir" -maxdepth 1 -name 'frame_[0-9][0-9][0-9][0-9][0-9][0-9].png' | wc -l)
if [[ "$frame_count" -eq 0 || ! -f "$frames_dir/frame_000000.png" ]]; then
  echo "make_video: no frames in '$frames_dir' (expected frame_000000.png, frame_000001.png, ...)" >&2
  exit 1
fi
# The frames must be frame_000000.png ... frame_<count-1>.png without a gap: ffmpeg would stop at
# the first gap and encode fewer frames than are there, and a gap means the folder mixes runs or
# lost frames. The highest number must then be count - 1.
last=$(find "$frames_dir" -maxdepth 1 -name 'frame_[0-9][0-9][0-9][0-9][0-9][0-9].png' -printf '%f\n' | sort | tail -n 1)
last_index=$((10#${last:6:6}))
if [[ "$last_index" -ne $((frame_count - 1)) ]]; then
  missing=$(comm -23 <(seq -f 'frame_%06g.png' 0 "$last_index") \
                     <(find "$frames_dir" -maxdepth 1 -name 'frame_[0-9][0-9][0-9][0-9][0-9][0-9].png' -printf '%f\n' | sort) | head -n 1)
  echo "make_video: '$frames_dir' has $frame_count frames numbered up to $last_index: the sequence has gaps" \
       "(first missing: $missing); refusing to encode an incomplete or mixed sequence" >&2
  exit 1
fi

# The scale filter rounds odd sizes down to even ones, which yuv420p needs.
ffmpeg -hide_banner -loglevel error -y -framerate "$fps" -i "$frames_dir/frame_%06d.png" \
  -vf "scale=trunc(iw/2)*2:trunc(ih/2)*2" -c:v libx264 -pix_fmt yuv420p "$output"

echo "make_video: wrote $output from $frame_count frames at $fps fps"

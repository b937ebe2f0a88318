#!/usr/bin/env bash
# x264 presets at a CRF against a lossless reference, on a real facies clip (docs/performance.md,
# "Video encoding"). Usage: bench/render/video_presets.sh FACIES_BINARY [WORKDIR]
# Captures the rgb24 frames `facies say` pipes to ffmpeg (a stand-in ffmpeg first on the PATH
# tees them), then encodes them as VideoWriter does for each preset and CRF, timing the encode
# (median of 3) and scoring SSIM and PSNR (ffmpeg's filters, in yuv420p) against the frames.
set -euo pipefail
facies=$(realpath "$1")
work=${2:-/dev/shm/facies-video-presets}
presets=${PRESETS:-"ultrafast superfast veryfast"}
crfs=${CRFS:-"16 18 20 22"}
threads=${THREADS:-0}  # x264's -threads (0: its choice)
mkdir -p "$work/bin"
cd "$work"
ffmpeg=$(command -v ffmpeg)
printf '#!/bin/sh\ntee %s/raw.rgb | %s "$@"\n' "$work" "$ffmpeg" > bin/ffmpeg
chmod +x bin/ffmpeg
sentence="Good morning. Today I will show you how a face moves when it speaks: the lips close \
for every b and p, the jaw opens on the vowels, and the eyes keep blinking all the while."
PATH="$work/bin:$PATH" "$facies" say "$sentence" -o say.mp4 > say.log 2>&1
frames=$(( $(stat -c %s raw.rgb) / (1280 * 720 * 3) ))
echo "$frames frames of 1280x720 ($(tail -1 say.log))"
raw=(-f rawvideo -pix_fmt rgb24 -s 1280x720 -r 30 -i raw.rgb)
printf '%-10s %4s %9s %8s %7s %10s\n' preset crf size_kB SSIM PSNR encode_fps
for preset in $presets; do
  for crf in $crfs; do
    times=()
    for run in 1 2 3; do
      start=$(date +%s.%N)
      "$ffmpeg" -y -nostdin -loglevel error "${raw[@]}" -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' \
        -c:v libx264 -preset "$preset" -crf "$crf" -threads:v "$threads" -pix_fmt yuv420p \
        -movflags +faststart "out_${preset}_$crf.mp4"
      times+=("$(echo "$(date +%s.%N) - $start" | bc)")
    done
    median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
    scores=$("$ffmpeg" -nostdin -i "out_${preset}_$crf.mp4" "${raw[@]}" -lavfi \
      "[0:v]split[a0][a1];[1:v]format=yuv420p,split[b0][b1];[a0][b0]ssim;[a1][b1]psnr" \
      -f null - 2>&1)
    ssim=$(echo "$scores" | sed -n 's/.*SSIM.* All:\([0-9.]*\).*/\1/p')
    psnr=$(echo "$scores" | sed -n 's/.*PSNR.* average:\([0-9.inf]*\).*/\1/p')
    size=$(( $(stat -c %s "out_${preset}_$crf.mp4") / 1024 ))
    printf '%-10s %4s %9s %8s %7s %10.0f\n' "$preset" "$crf" "$size" "$ssim" "$psnr" \
      "$(echo "$frames / $median" | bc -l)"
  done
done

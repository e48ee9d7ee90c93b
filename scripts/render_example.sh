#!/usr/bin/env bash
# Regenerates the README's example video, its sidecar JSON and its GIF preview under results/videos/ from
# scenarios/render_example.yaml (docs/render.md). Usage: scripts/render_example.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -x "$build/ipbench" ] || scripts/setup.sh --build-dir "$build"
status=0
"$build/ipbench" render scenarios/render_example.yaml --out results/videos/render_example.mp4 \
  --gif results/videos/render_example.gif || status=$?
# Exit code 1 says a run failed (the video then shows FAILED on that tile); anything above is an error.
if [ "$status" -gt 1 ]; then exit "$status"; fi
ls -l results/videos/render_example.*

#!/usr/bin/env bash
# Opens each sample in a real GLFW window under Xvfb, draws a few frames and closes it.
set -euo pipefail
bin=$1
shift
command -v xvfb-run >/dev/null || { echo "windowed_smoke: xvfb-run is missing (scripts/setup installs xvfb)"; exit 1; }
status=0
for sample in "$@"; do
  for api in gl33 gles30; do
    if xvfb-run -a -s "-screen 0 640x480x24" "$bin/$sample" --frames 3 --size 320x240 --api "$api"; then
      echo "ok   $sample $api"
    else
      echo "FAIL $sample $api"
      status=1
    fi
  done
done
# The viewer with its panel (desktop GL) and without (GLES): a few frames and a screenshot.
shots=$(mktemp -d)
for api in gl33 gles30; do
  if xvfb-run -a -s "-screen 0 640x480x24" "$bin/sinew" view --demo --api "$api" --size 640x480 --frames 5 \
       --screenshot "$shots/view_$api.png" && [ -s "$shots/view_$api.png" ]; then
    echo "ok   sinew view $api"
  else
    echo "FAIL sinew view $api"
    status=1
  fi
done
rm -rf "$shots"
exit $status

#!/usr/bin/env bash
# Makes the README's screenshots from the current build: the trainer window running the demo
# session (docs/screenshot.png) and Training mode mid-lesson (docs/training.png), on a virtual
# X display (Xvfb :99) with Mesa's software Vulkan. Needs `xvfb` and `mesa-vulkan-drivers`.
# `.ci/run` runs it after the tests, so a screenshot of an older build cannot survive: both
# files are removed first, and the script fails unless both are made again.
set -euo pipefail
cd "$(dirname "$0")/.."

# The same flags as the CI's test build, so nothing is compiled again.
cargo build --all-features -p taskman --bin taskman --example training_screenshot
Xvfb :99 -screen 0 1600x1000x24 -nolisten tcp &
xvfb=$!
trap 'kill $xvfb' EXIT
export DISPLAY=:99 WGPU_BACKEND=vulkan
XDG_RUNTIME_DIR=$(mktemp -d)
export XDG_RUNTIME_DIR
# Xvfb takes a moment to accept clients: wait for its socket.
for _ in $(seq 100); do [[ -S /tmp/.X11-unix/X99 ]] && break; sleep 0.1; done

shots=(docs/screenshot.png docs/training.png)
rm -f "${shots[@]}"
# Each frame advances the session by 0.1 s, however fast the renderer: frame 120 is 12 s into
# the demo session, where the synthetic operator holds the box in a 3-finger grasp.
target/debug/taskman window --seed 3 --object box --frames 120 --frame-step 0.1 --render-scale 1 --screenshot docs/screenshot.png
target/debug/examples/training_screenshot docs/training.png
for f in "${shots[@]}"; do
  if [[ ! -s $f ]]; then
    echo "docs/screenshots.sh: $f was not made" >&2
    exit 1
  fi
done
echo "wrote ${shots[*]}"

#!/bin/sh
# Render a tileshade scene file with Debian's f3d (apt-get install -y f3d xvfb) and time
# whole f3d processes:  bench/peers/f3d_frame.sh SCENE.toml OUT.png [--frames N] [--json J]
# One Xvfb server (xvfb-run) for all runs; its start-up is not timed. The work is done by
# f3d_frame.py (python3 >= 3.11 for tomllib, no other modules).
here=$(dirname "$0")
exec xvfb-run -a -s "-screen 0 4096x4096x24" python3 "$here/f3d_frame.py" "$@"

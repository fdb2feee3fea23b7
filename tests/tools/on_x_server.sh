#!/bin/sh
# on_x_server.sh SCREEN COMMAND [ARG...]: runs COMMAND on a private Xvfb
# server (SCREEN like 1400x900x24) and exits with COMMAND's status.
# Xvfb picks a free display itself (-displayfd), so parallel tests never
# race for one; xvfb-run -a does, and its clean-up could replace the
# command's status with its own (exit 5).
screen=$1
shift
ready=$(mktemp) || exit 1
Xvfb -displayfd 3 -screen 0 "$screen" -nolisten tcp 3>"$ready" 2>/dev/null &
server=$!
tries=0
while [ ! -s "$ready" ] && kill -0 "$server" 2>/dev/null && [ "$tries" -lt 400 ]; do
  sleep 0.05
  tries=$((tries + 1))
done
display=$(head -n 1 "$ready")
rm -f "$ready"
if [ -z "$display" ]; then
  echo "on_x_server.sh: Xvfb did not start" >&2
  kill "$server" 2>/dev/null
  exit 1
fi
DISPLAY=":$display" "$@"
status=$?
kill "$server" 2>/dev/null
wait "$server" 2>/dev/null
exit "$status"

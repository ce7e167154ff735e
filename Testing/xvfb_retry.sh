#!/bin/sh
# Runs a command under `xvfb-run -a` (1280x1024x24 screen), and again, up to 3 times, only when
# it could not reach its X server: under load Xvfb sometimes is not accepting connections when
# the command starts ("bad X server connection"), which says nothing about the command. Any other
# failure is returned at once, with the command's output and exit code.
#
#   sh Testing/xvfb_retry.sh COMMAND [ARGUMENTS ...]
out=$(mktemp)
trap 'rm -f "$out"' EXIT
attempt=1
while :; do
  xvfb-run -a -s "-screen 0 1280x1024x24" "$@" >"$out" 2>&1
  rc=$?
  cat "$out"
  if [ "$rc" -eq 0 ] || [ "$attempt" -ge 3 ] ||
    ! grep -q -e "bad X server connection" -e "Xvfb failed to start" "$out"; then
    exit "$rc"
  fi
  echo "xvfb_retry.sh: the X server was not reachable (attempt $attempt); running again"
  attempt=$((attempt + 1))
  sleep 2
done

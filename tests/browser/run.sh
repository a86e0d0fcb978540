#!/usr/bin/env bash
# The report page in a real browser. Runs `forager reproduce --quick --out DIR`,
# opens DIR/index.html in headless Chromium and checks (tests/browser/check_page.py,
# over the DevTools protocol) that every figure is rendered with a non-zero size, no
# image or link is broken, nothing outside DIR is loaded and the console shows no
# error; writes DIR/screenshot.png (the whole page) and prints its path and the time.
#
# Usage: tests/browser/run.sh [FORAGER [DIR]]
#   FORAGER  the forager binary (default target/release/forager); nothing is built here
#   DIR      the report folder (default target/browser-report; replaced)
# With CHECK_ONLY=1 the page already in DIR is checked, nothing is run (to try the
# check on a page broken by hand).
#
# Installs Debian's chromium with apt-get when it is missing (CI runs as root). The
# browser runs in a process group of its own and is stopped by its pid on every exit.
set -euo pipefail
cd "$(dirname "$0")/../.."
forager=${1:-target/release/forager}
dir=${2:-target/browser-report}
start=$(date +%s.%N)

if ! command -v chromium >/dev/null 2>&1; then
  echo "browser test: installing chromium"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi

if [ "${CHECK_ONLY:-0}" != 1 ]; then
  [ -x "$forager" ] || { echo "browser test: no forager binary at $forager (build it first)" >&2; exit 1; }
  "$forager" reproduce --quick --out "$dir" 2>/dev/null
fi
[ -f "$dir/index.html" ] || { echo "browser test: no $dir/index.html" >&2; exit 1; }

profile=$(mktemp -d /tmp/forager-browser.XXXXXX)
pid=
stop() {
  if [ -n "$pid" ]; then
    kill -TERM -- "-$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  fi
  rm -rf "$profile"
}
trap stop EXIT
trap 'exit 130' INT TERM HUP

# setsid: the browser and its helpers form a process group whose id is $pid.
setsid chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
  --no-default-browser-check --disable-extensions --disable-background-networking \
  --disable-component-update --disable-sync --disable-crash-reporter \
  --remote-debugging-address=127.0.0.1 --remote-debugging-port=0 \
  --user-data-dir="$profile" about:blank >"$profile.log" 2>&1 &
pid=$!
for _ in $(seq 300); do
  [ -s "$profile/DevToolsActivePort" ] && break
  kill -0 "$pid" 2>/dev/null || { cat "$profile.log" >&2; rm -f "$profile.log"; echo "browser test: chromium did not start" >&2; exit 1; }
  sleep 0.1
done
rm -f "$profile.log"
[ -s "$profile/DevToolsActivePort" ] || { echo "browser test: chromium opened no DevTools port" >&2; exit 1; }
port=$(head -n 1 "$profile/DevToolsActivePort")

shot="$(cd "$dir" && pwd)/screenshot.png"
status=0
python3 tests/browser/check_page.py "$port" "$dir" "$shot" || status=$?
secs=$(echo "$(date +%s.%N) - $start" | bc)
if [ "$status" = 0 ]; then
  printf 'browser test: %s/index.html passed; screenshot %s; %.1f s\n' "$dir" "$shot" "$secs"
else
  printf 'browser test: %s/index.html FAILED; screenshot %s; %.1f s\n' "$dir" "$shot" "$secs"
fi
exit "$status"

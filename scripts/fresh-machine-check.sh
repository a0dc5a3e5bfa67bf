#!/usr/bin/env bash
# The README's quick start on a fresh machine, checked on this one:
#
#   bash scripts/fresh-machine-check.sh [REF]        (REF: the commit to check, default HEAD)
#
# Clones the repository (REF) into a temporary directory and runs the README's two commands,
# `npm ci && npm run demo`, then `npm test`, as a machine with only Node.js 20 and npm would:
# - a PATH without chromium, ffmpeg/ffprobe, mosquitto, rabbitmq-server, redis-server and the PostgreSQL programs (a temporary
#   bin directory linking every other program of this PATH);
# - OPENHPS_TEST_SERVICES=own: the tests start their own PostgreSQL, MQTT broker, Chromium and
#   ffmpeg from npm packages instead of using this machine's;
# - OPENHPS_OPENCV_NATIVE=0: no native OpenCV build (WASM only; the native tests are pending);
# - an empty npm cache (FRESH_NPM_CACHE=shared reuses this machine's: faster, less fresh);
# - none of the settings that point the tests elsewhere (OPENHPS_TEST_PG, CHROMIUM_PATH, ...).
# Prints the wall time of npm ci, the demo and npm test, and fails when a command or a test fails,
# or when the demo is over its budget (DEMO_BUDGET_S, default 30 s). On a machine busy with other
# work the wall time says more about that work than about the demo, so the budget is checked on
# the demo's CPU time (user + system of its processes: its wall time on an idle machine, since it
# runs on one thread), and the wall time and load average are printed beside it.
# Logs stay in the directory printed at the end; KEEP=1 keeps the clone too.
set -euo pipefail

SRC="$(cd "$(dirname "$0")/.." && pwd)"
REF="${1:-HEAD}"
BUDGET="${DEMO_BUDGET_S:-30}"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/openhps-fresh-XXXXXX")"
LOGS="$(mktemp -d "${TMPDIR:-/tmp}/openhps-fresh-logs-XXXXXX")"
# run as root, the private PostgreSQL runs as an unprivileged user, who must reach its binaries
chmod 755 "$WORK"
cleanup() { [ "${KEEP:-0}" = 1 ] || rm -rf "$WORK"; }
trap cleanup EXIT
say() { echo "[fresh-machine $(date -u +%H:%M:%S)] $*"; }

say "cloning $SRC at $(git -C "$SRC" rev-parse --short "$REF") into $WORK/repo"
git clone --quiet --no-hardlinks "$SRC" "$WORK/repo"
git -C "$WORK/repo" checkout --quiet --detach "$(git -C "$SRC" rev-parse "$REF")"

# A PATH without the programs a fresh machine does not have.
HIDDEN='^(chromium.*|chrome|google-chrome.*|ffmpeg|ffprobe|ffplay|mosquitto.*|postgres|postmaster|initdb|pg_.*|psql|opencv_.*|rabbitmq.*|redis-.*|erl|erlc|epmd)$'
BIN="$WORK/bin"
mkdir -p "$BIN"
IFS=: read -r -a dirs <<< "$PATH"
for dir in "${dirs[@]}"; do
    [ -d "$dir" ] || continue
    for f in "$dir"/*; do
        name="$(basename "$f")"
        if [ -x "$f" ] && [ ! -d "$f" ] && [ ! -e "$BIN/$name" ] && ! [[ "$name" =~ $HIDDEN ]]; then ln -s "$f" "$BIN/$name"; fi
    done
done
for tool in chromium ffmpeg ffprobe mosquitto postgres rabbitmq-server redis-server; do
    if PATH="$BIN" command -v "$tool" >/dev/null; then
        echo "fresh-machine: $tool is still on the PATH" >&2
        exit 1
    fi
done

unset OPENHPS_REQUIRE_RABBITMQ OPENHPS_REQUIRE_REDIS OPENHPS_REQUIRE_MOSQUITTO RABBITMQ_SERVER OPENHPS_TEST_PG OPENHPS_TEST_MQTT CHROMIUM_PATH FFMPEG_PATH FFPROBE_PATH MOSQUITTO_PATH PGUSER PGHOST PGPORT \
    OPENHPS_OPENCV_BACKEND OPENHPS_REQUIRE_NATIVE_OPENCV OPENCV_INCLUDE_DIR OPENCV_LIB_DIR MQTT_URL
export PATH="$BIN" OPENHPS_TEST_SERVICES=own OPENHPS_OPENCV_NATIVE=0
if [ "${FRESH_NPM_CACHE:-fresh}" != shared ]; then export npm_config_cache="$WORK/npm-cache"; fi

cd "$WORK/repo"
TIMEFORMAT='%R %U %S'
# runs "$@" with its output in $LOGS/$name.log; sets WALL, CPU (user + system) and STATUS
timed() {
    local name="$1" user sys
    shift
    set +e
    { time "$@" >"$LOGS/$name.log" 2>&1; } 2>"$LOGS/$name.time"
    STATUS=$?
    set -e
    read -r WALL user sys < <(tail -1 "$LOGS/$name.time")
    CPU="$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.1f", u + s }')"
}

say "node $(node --version), npm $(npm --version), load average $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"
say "npm ci"
timed npm-ci npm ci --no-audit --no-fund
NPM_CI="$WALL"
[ "$STATUS" = 0 ] || { tail -30 "$LOGS/npm-ci.log"; echo "fresh-machine: npm ci failed (exit $STATUS); log: $LOGS/npm-ci.log" >&2; exit 1; }
say "npm ci: $NPM_CI s"

say "npm run demo"
LOAD_BEFORE="$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo '?')"
timed demo npm run demo
DEMO_WALL="$WALL"
DEMO_CPU="$CPU"
[ "$STATUS" = 0 ] || { tail -30 "$LOGS/demo.log"; echo "fresh-machine: npm run demo failed (exit $STATUS); log: $LOGS/demo.log" >&2; exit 1; }
grep -E '^\| |wall time:|using the' "$LOGS/demo.log" || true
say "npm run demo: $DEMO_WALL s wall, $DEMO_CPU s CPU (load average $LOAD_BEFORE when it started)"

say "npm test"
timed test npm test
TEST_WALL="$WALL"
TEST_STATUS="$STATUS"
grep -E '\[test services\]|native OpenCV backend not built' "$LOGS/test.log" | sort -u || true
grep -E '^ +[0-9]+ (passing|failing|pending)' "$LOGS/test.log" || true
say "npm test: $TEST_WALL s (exit $TEST_STATUS)"

echo
echo "fresh-machine check of $(git rev-parse --short HEAD): npm ci ${NPM_CI} s, npm run demo ${DEMO_WALL} s wall (${DEMO_CPU} s CPU), npm test ${TEST_WALL} s"
echo "logs: $LOGS"
failed=0
if [ "$TEST_STATUS" != 0 ]; then
    grep -A20 -E '^ +[0-9]+ failing' "$LOGS/test.log" | head -60 || true
    echo "fresh-machine: npm test failed (exit $TEST_STATUS)" >&2
    failed=1
fi
if awk -v c="$DEMO_CPU" -v b="$BUDGET" 'BEGIN { exit !(c > b) }'; then
    echo "fresh-machine: the demo needed ${DEMO_CPU} s of CPU, over its ${BUDGET} s budget" >&2
    failed=1
elif awk -v w="$DEMO_WALL" -v b="$BUDGET" 'BEGIN { exit !(w > b) }'; then
    echo "fresh-machine: note: the demo took ${DEMO_WALL} s of wall time on a machine busy with other work (load average $LOAD_BEFORE); its ${DEMO_CPU} s of CPU are within the ${BUDGET} s budget"
fi
exit "$failed"

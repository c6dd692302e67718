#!/usr/bin/env bash
# The demo performer over UDP on 127.0.0.1 (issue 14 item 3): puppetry-puppet --stream udp:0
# (a free port, read from its "listening on" line), puppetry-record --replay DEMO --rate 2 --to
# udp:PORT; the puppet ends by --stream-timeout 3 (a bounded run) and its timeline must have the
# mode of the --recording run (REC_TIMELINE) on >= MIN_PERMILLE of the frames.
# Usage: run_stream_udp.sh PUPPET RECORD DEMO OUT REC_TIMELINE MIN_PERMILLE
set -euo pipefail
puppet=$1 record=$2 demo=$3 out=$4 rec=$5 min=$6
rm -rf "$out" && mkdir -p "$out"
"$puppet" --stream udp:0 --stream-timeout 3 --quiet --out "$out/udp" > "$out/puppet.out" 2> "$out/puppet.err" &
pid=$!
port=""
for _ in $(seq 1 1800); do
  port=$(sed -n 's/.*listening on udp 127\.0\.0\.1:\([0-9][0-9]*\).*/\1/p' "$out/puppet.err")
  [ -n "$port" ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
if [ -z "$port" ]; then echo "the puppet did not listen"; cat "$out/puppet.err"; kill "$pid" 2>/dev/null; exit 1; fi
"$record" --replay "$demo" --rate 2 --to "udp:$port"
wait "$pid"
cat "$out/puppet.err"
[ -f "$rec" ] || { echo "no --recording timeline at $rec"; exit 1; }
grep -o '{"mode":"[A-Z]*"' "$rec" > "$out/rec.modes"
grep -o '{"mode":"[A-Z]*"' "$out/udp/timeline.json" > "$out/udp.modes"
n=$(wc -l < "$out/rec.modes")
same=$(paste -d' ' "$out/rec.modes" "$out/udp.modes" | awk '$1 == $2 { s++ } END { print s + 0 }')
permille=$((same * 1000 / n))
echo "udp: $(wc -l < "$out/udp.modes") frames, the mode of --recording on $same of $n ($permille per mille)"
[ "$permille" -ge "$min" ] || { echo "under $min per mille"; exit 1; }

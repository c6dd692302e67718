#!/usr/bin/env bash
# Runs puppetry-puppet over every real Kinect recording listed in MIMICRY.tsv and prints a
# markdown table: per recording, its action(s) and the share of frames per mode and per motion.
# Usage: scripts/puppet-kinect-table.sh [build-dir] [--database INDEX.tsv]
#   default database: $PUPPETRY_DATA/cmu/INDEX.tsv (default ../shared/data), else data/demo/INDEX.tsv
set -euo pipefail
BUILD="${1:-build}"
shift || true
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
PUPPET="$BUILD/examples/puppet/puppetry-puppet"
DATA="${PUPPETRY_DATA:-$ROOT/../shared/data}"
KINECT="$DATA/kinect"
[ -x "$PUPPET" ] || { echo "puppet-kinect-table: $PUPPET not built" >&2; exit 1; }
[ -f "$KINECT/MIMICRY.tsv" ] || { echo "puppet-kinect-table: $KINECT/MIMICRY.tsv not found (set PUPPETRY_DATA)" >&2; exit 1; }
DATABASE=""
if [ "${1:-}" = "--database" ] && [ -n "${2:-}" ]; then DATABASE="$2"; fi
if [ -z "$DATABASE" ]; then
  if [ -f "$DATA/cmu/INDEX.tsv" ]; then DATABASE="$DATA/cmu/INDEX.tsv"; else DATABASE="$ROOT/data/demo/INDEX.tsv"; fi
fi
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
# one line per recording: file, format, actions
python3 - "$KINECT/MIMICRY.tsv" > "$TMP/files.tsv" <<'PY'
import sys, collections
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])][1:]
acts = collections.OrderedDict()
for r in rows:
    acts.setdefault((r[0], r[1]), [])
    if r[6] not in acts[(r[0], r[1])]: acts[(r[0], r[1])].append(r[6])
for (f, fmt), a in acts.items(): print("\t".join([f, fmt, ", ".join(a)]))
PY
n=0
while IFS=$'\t' read -r file format actions; do
  n=$((n + 1))
  out="$TMP/r$n"
  if "$PUPPET" --kinect-dataset "$format" "$KINECT/$file" --database "$DATABASE" --no-mimicry --quiet --out "$out" > "$out.log" 2>&1; then
    printf '%s\t%s\t%s\n' "$file" "$actions" "$out/summary.json" >> "$TMP/done.tsv"
  else
    printf '%s\t%s\tFAILED: %s\n' "$file" "$actions" "$(tail -1 "$out.log")" >> "$TMP/done.tsv"
  fi
done < "$TMP/files.tsv"
echo "database: $DATABASE"
python3 - "$TMP/done.tsv" <<'PY'
import sys, json
print("| recording | action | frames | finite | DM | MC | HC | motions (share of frames, MC + HC) |")
print("|---|---|---:|---|---:|---:|---:|---|")
for line in open(sys.argv[1]):
    f, a, s = line.rstrip("\n").split("\t")
    if s.startswith("FAILED"):
        print("| %s | %s | | %s | | | | |" % (f.split("/")[-1], a, s)); continue
    j = json.load(open(s))
    m = j.get("mode", {})
    mot = sorted(((v, k) for k, v in j.get("motion", {}).items() if k != "-"), reverse=True)
    mt = ", ".join("%s %.0f %%" % (k, 100 * v) for v, k in mot if v >= 0.005)
    if len(a) > 40: a = a[:37] + "..."
    print("| %s | %s | %d | %s | %.0f %% | %.0f %% | %.0f %% | %s |" % (f.split("/")[-1].replace("_skeleton3D.txt", ""), a, j["frames"],
          "yes" if j["finite"] else "**no**", 100 * m.get("DM", 0), 100 * m.get("MC", 0), 100 * m.get("HC", 0), mt or "-"))
PY

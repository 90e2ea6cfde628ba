#!/usr/bin/env bash
# Reproduce the paper (Emiris, Mantzaflaris, Mourrain 2013): Table 1, Figures 1 and 5, the
# Apollonius and ellipse figures, and the runs beyond it (scaling to 10^6 sites, CGAL ratios),
# then assemble the report REPRODUCTION.md beside the outputs.
#
#   bash scripts/reproduce.sh            full mode: writes papers/emm2013/REPRODUCTION.md,
#                                        papers/emm2013/results/ and papers/emm2013/figures/
#                                        (long: l_8 diagrams and 10^5 sites; a progress line
#                                        per run on standard error)
#   bash scripts/reproduce.sh --quick    quick mode (about a minute on 2 cores) into
#                                        out/reproduce-quick/
#   options: --out DIR (another output directory), --parts table1,figures,scaling (rerun only
#            these; the report is reassembled from whatever DIR holds), --no-build;
#            the part `rerun` (not in the default list) measures Table 1 again for the three
#            fast types into DIR/results/rerun/, to see how much the times moved with the load
#
# Needs a configured release build (it runs `cmake --preset release` and builds the four
# programs it uses unless --no-build). PNGs need rsvg-convert (librsvg2-bin).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

quick=0
out=""
parts="table1,figures,scaling"
build=1
while [[ $# -gt 0 ]]; do
    case "$1" in
        --quick) quick=1 ;;
        --out) out="$2"; shift ;;
        --parts) parts="$2"; shift ;;
        --no-build) build=0 ;;
        *) echo "usage: bash scripts/reproduce.sh [--quick] [--out DIR] [--parts table1,figures,scaling] [--no-build]" >&2; exit 2 ;;
    esac
    shift
done
if [[ -z "$out" ]]; then
    if [[ $quick == 1 ]]; then out=out/reproduce-quick; else out=papers/emm2013; fi
fi
mkdir -p "$out/results" "$out/figures"
qflag=()
[[ $quick == 1 ]] && qflag=(--quick)

if [[ $build == 1 ]]; then
    cmake --preset release >/dev/null
    cmake --build --preset release --target algvor table1 figures bench_diagram
fi
bin=build/release/experiments
load() { cut -d' ' -f1-3 /proc/loadavg; }

has() { [[ ",$parts," == *",$1,"* ]]; }
if has table1; then
    echo "reproduce: Table 1 ($( [[ $quick == 1 ]] && echo quick || echo full ) mode)" >&2
    l0=$(load)
    "$bin/table1" "${qflag[@]}" --out "$out/results"
    echo "- Table 1: load average $l0 at the start, $(load) at the end ($(date -u +%H:%MZ))" > "$out/results/load-table1.txt"
fi
if has rerun; then
    echo "reproduce: Table 1 again, point, anisotropic, l_4 (timing rerun)" >&2
    l0=$(load)
    "$bin/table1" "${qflag[@]}" --types point,anisotropic,lp4 --out "$out/results/rerun"
    echo "- Table 1 rerun: load average $l0 at the start, $(load) at the end ($(date -u +%H:%MZ))" > "$out/results/load-rerun.txt"
fi
if has figures; then
    echo "reproduce: figures" >&2
    "$bin/figures" "${qflag[@]}" --out "$out/figures"
    if command -v rsvg-convert >/dev/null; then
        for svg in "$out"/figures/*.svg; do
            rsvg-convert -w 1000 "$svg" -o "${svg%.svg}.png"
        done
    else
        echo "reproduce: rsvg-convert is missing (librsvg2-bin): no PNGs" >&2
    fi
fi
if has scaling; then
    echo "reproduce: scaling and CGAL" >&2
    l0=$(load)
    # The largest runs (10^6 points: about 13 GB, 750 s) get 85% of the memory available now
    # (at least the harness's default 8 GB) and 1500 s; bench_diagram skips, and reports, any
    # n whose extrapolated need exceeds them.
    avail_kb=$(awk '/^MemAvailable:/ {print $2}' /proc/meminfo)
    mem_gb=$(( avail_kb * 85 / 100 / 1048576 ))
    (( mem_gb < 8 )) && mem_gb=8
    "$bin/bench_diagram" "${qflag[@]}" --out "$out/results" --memory-gb "$mem_gb" --limit 1500
    echo "- scaling: load average $l0 at the start, $(load) at the end ($(date -u +%H:%MZ))" > "$out/results/load-scaling.txt"
fi

# The report.
report="$out/REPRODUCTION.md"
part() { if [[ -f "$1" ]]; then cat "$1"; else echo "*Not run yet: \`$1\` is missing (rerun with --parts).*"; fi; echo; }
pngs_missing=""
command -v rsvg-convert >/dev/null || pngs_missing="(rsvg-convert was missing: only the SVGs exist.)"
{
    echo "# Reproducing Emiris, Mantzaflaris, Mourrain (2013) with algvor"
    echo
    echo "Assembled by \`bash scripts/reproduce.sh$( [[ $quick == 1 ]] && echo ' --quick')\` on $(date -u +%Y-%m-%dT%H:%MZ)"
    echo "from its runs (the raw data: \`results/\`, the pictures: \`figures/\`); each section says"
    echo "when and at which git revision it was measured, since parts can be rerun alone"
    echo "(\`--parts\`). The paper's own numbers are in \`papers/emm2013/table1.csv\`, the"
    echo "settings it states and the ones we had to choose in \`papers/emm2013/SETTINGS.md\` and"
    echo "\`settings.json\`."
    echo
    echo "Machine load while measuring (this machine has 2 cores, shared with other jobs):"
    echo
    cat "$out/results/load-table1.txt" 2>/dev/null || echo "- Table 1: not recorded"
    cat "$out/results/load-scaling.txt" 2>/dev/null || echo "- scaling: not recorded"
    cat "$out/results/load-rerun.txt" 2>/dev/null || true
    echo
    echo "## Table 1"
    echo
    part "$out/results/table1.md"
    if [[ -f "$out/results/rerun/table1.md" ]]; then
        echo "### Timing rerun of the three fast types (\`--parts rerun\`)"
        echo
        echo "The same scenes measured again later, to show how much the times move with the"
        echo "machine's load; the statistics are identical by construction (deterministic)."
        echo
        sed -n '1,/^$/p;/^| diagram | n | paper s/,/^$/p' "$out/results/rerun/table1.md"
    fi
    echo "## Figures"
    echo
    echo "$pngs_missing"
    sed 's#](\([^)]*\.png\))#](figures/\1)#' "$out/figures/figures.md" 2>/dev/null ||
        echo "*Not run yet: rerun with --parts figures.*"
    echo
    echo "## Beyond the paper: scaling and CGAL"
    echo
    part "$out/results/scaling.md"
    echo "## Where we differ from the paper, and why"
    echo
    cat papers/emm2013/DISCUSSION.md
} > "$report.tmp"
mv "$report.tmp" "$report"
echo "reproduce: wrote $report" >&2

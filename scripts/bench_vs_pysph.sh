#!/usr/bin/env bash
# Side by side with PySPH: its 2D WCSPH dam break (scripts/pysph_dam_break.py, m and h consistent
# with dx) and our cases/dam_break.yaml with the same geometry, dx, h/dx, c0, alpha and end time.
# Prints both wall times, both particle-RHS-evaluations per second and the ratios.
#
#   bash scripts/bench_vs_pysph.sh [DX=0.01] [END_TIME_S=0.2]
#
# PySPH 1.0b2 is installed once into its own virtual environment outside the repo
# ($PYSPH_VENV, default ~/.cache/wcsph-spim/pysph-venv). Run it on an idle machine.
set -euo pipefail
DX=${1:-0.01}
TEND=${2:-0.2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
VENV=${PYSPH_VENV:-$HOME/.cache/wcsph-spim/pysph-venv}
PY=${PYTHON:-python3}
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c "import pysph" 2>/dev/null; then
  echo "installing pysph==1.0b2 into $VENV ..." >&2
  "$PY" -m venv "$VENV"
  "$VENV/bin/pip" install -q --upgrade pip setuptools wheel
  "$VENV/bin/pip" install -q "pysph==1.0b2"
fi
[ -x "$ROOT/.venv/bin/wcsph-spim" ] || make -C "$ROOT" install >&2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
C0=$("$ROOT/.venv/bin/python" -c "import math; print(10 * math.sqrt(2 * 9.81 * 2.0))")   # PySPH's c0

run_pysph() {   # $1: extra option (--openmp or nothing); prints the JSON line
  mkdir -p "$WORK/pysph$1"
  local start end
  start=$(date +%s.%N)
  (cd "$WORK/pysph$1" && "$VENV/bin/python" "$ROOT/scripts/pysph_dam_break.py" --dx "$DX" --tf "$TEND" $1 \
      --disable-output -q --directory "$WORK/pysph$1/out") | grep PYSPH_RESULT | sed 's/PYSPH_RESULT //' > "$WORK/pysph$1.json"
  end=$(date +%s.%N)
  "$ROOT/.venv/bin/python" - "$WORK/pysph$1.json" "$start" "$end" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1])); d["process_wall_s"] = float(sys.argv[3]) - float(sys.argv[2])
json.dump(d, open(sys.argv[1], "w"))
PYEOF
}

echo "PySPH 1.0b2, OpenMP (compiles its kernels on the first call; the solve is timed apart) ..." >&2
run_pysph --openmp
echo "PySPH 1.0b2, serial ..." >&2
run_pysph ""
for CFL in 0.25 0.3; do     # our default, and PySPH's (its dt = 0.3 min(h/(c+v), sqrt(h/f), ...))
  echo "wcsph-spim, CFL $CFL ..." >&2
  start=$(date +%s.%N)
  "$ROOT/.venv/bin/wcsph-spim" run "$ROOT/cases/dam_break.yaml" --dx "$DX" --end-time "$TEND" --quiet \
      --out "$WORK/ours_$CFL" --set time.cfl="$CFL" \
      --set fluid.sound_speed_m_per_s="$C0" --set fluid.artificial_viscosity_alpha=0.1 \
      --set discretisation.smoothing_length_ratio=1.3 --set tank.y_max_m=4.0 \
      --set output.field_interval_s=null --set output.probe_interval_s=0.01 > /dev/null 2>&1
  end=$(date +%s.%N)
  echo "$start $end" > "$WORK/ours_$CFL/process_wall"
done

"$ROOT/.venv/bin/python" - "$WORK" "$DX" "$TEND" <<'PYEOF'
import json, os, platform, sys
work, dx, tend = sys.argv[1], sys.argv[2], sys.argv[3]
runs = {"PySPH OpenMP": json.load(open(os.path.join(work, "pysph--openmp.json"))),
        "PySPH serial": json.load(open(os.path.join(work, "pysph.json")))}
for cfl in ("0.25", "0.3"):
    d = os.path.join(work, f"ours_{cfl}")
    s = json.load(open(os.path.join(d, "summary.json")))
    start, end = map(float, open(os.path.join(d, "process_wall")).read().split())
    runs[f"wcsph-spim, CFL {cfl}"] = {
        "fluid_particles": s["particles"]["fluid"], "all_particles": s["particles"]["total"], "steps": s["steps"],
        "rhs_evaluations": s["rhs_evaluations"], "wall_time_s": s["wall_time_s"], "process_wall_s": end - start}
print(f"dam break 1 x 2 m column, 4 x 4 m tank, dx = {dx} m, h = 1.3 dx, to t = {tend} s; "
      f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores")
print("| code | fluid particles | all particles | steps | RHS evaluations | solve wall [s] | process wall [s] "
      "| fluid particle-RHS-evaluations / s | all particle-RHS-evaluations / s |")
print("|---|---|---|---|---|---|---|---|---|")
for name, r in runs.items():
    r["rate_fluid"] = r["fluid_particles"] * r["rhs_evaluations"] / r["wall_time_s"]
    r["rate_all"] = r["all_particles"] * r["rhs_evaluations"] / r["wall_time_s"]
    print(f"| {name} | {r['fluid_particles']:,} | {r['all_particles']:,} | {r['steps']:,} | {r['rhs_evaluations']:,} "
          f"| {r['wall_time_s']:.1f} | {r['process_wall_s']:.1f} | {r['rate_fluid'] / 1e6:.2f} M | {r['rate_all'] / 1e6:.2f} M |")
p = runs["PySPH OpenMP"]
for cfl in ("0.25", "0.3"):
    o = runs[f"wcsph-spim, CFL {cfl}"]
    print(f"ratio wcsph-spim (CFL {cfl}) / PySPH OpenMP: fluid particle-RHS-evaluations/s "
          f"{o['rate_fluid'] / p['rate_fluid']:.2f} x, all-particle {o['rate_all'] / p['rate_all']:.2f} x; "
          f"wall time to t = {tend} s: PySPH / ours = {p['wall_time_s'] / o['wall_time_s']:.2f} (solve), "
          f"{p['process_wall_s'] / o['process_wall_s']:.2f} (process)")
PYEOF

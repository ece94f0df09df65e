#!/usr/bin/env bash
# Peak memory and wall time of every command the README shows, one concrete instance
# each (A = 8.57 where the README writes A, the paper's preset for <design flags>), from
# /usr/bin/time -v. Usage: scripts/readme-resources.sh [softfuse binary] > table.md
# (build first: cargo build --release -p softfuse-cli). Writes data to a temporary
# directory, never into data/.
set -u
bin="${1:-target/release/softfuse}"
out="$(mktemp -d)"
run() {
  /usr/bin/time -v "$bin" "$@" > /dev/null 2> "$out/time.txt"
  local rc=$?
  local rss wall
  rss=$(awk '/Maximum resident/ {print $6}' "$out/time.txt")
  wall=$(awk '/Elapsed/ {print $8}' "$out/time.txt")
  printf '| `softfuse %s` | %s | %.0f MB | %s |\n' "$*" "$rc" "$(echo "$rss / 1000" | bc -l)" "$wall"
}
echo "| command | exit | peak RSS | wall |"
echo "|---|---|---|---|"
run size gap --target 25mL/min --preset pnas-small --tol modulus=10% --tol depth=0.05mm
run qc --radius 30mm --depth 2mm --gap 100um --modulus 880Pa --viscosity 1mPa.s --flux 20mL/min
run qc --preset pnas-small --modulus 500kPa --gap 20um --bulk-modulus 2GPa --tol bulk-modulus=10%
run verify --preset pnas-small
run verify --preset pnas-small --transient
run profile --preset pnas-small --flux 20mL/min
run fold --aspect 8.57
run fold --aspect 8.57 --timing --no-error
run fold --aspect inf
run branch --aspect 8.57
run convergence --aspect 8.57
run convergence --aspect 0.5
run fold --aspect 8.57 --compressibility 1e-4
run critical-compressibility --aspect 8.57
run simulate --preset pnas-small --flux 30mL/min
run simulate --aspect 8.57 --flux-ratio 1.2
run characteristic --preset pnas-small --flux 40mL/min
run characteristic --aspect 8.57
run surrogate
run sweep --preset pnas-small --flux 24mL/min --tol gap=5um --vary gap=80um..120um --steps 5
run qc --preset pnas-small --flux 24mL/min --tol gap=normal:2um --tol modulus=10% --tol radius=0.5mm --samples 100000
run plot tolerance --preset pnas-small --flux 24mL/min --tol gap=normal:2um --samples 100000 --out "$out/tolerance.png"
run report --preset pnas-small --flux 24mL/min --tol gap=normal:2um --verify --out "$out/report"
run fold --aspect 200
run fold --aspect 1000
run table --out "$out/data"
run table --compressible --out "$out/data"
rm -rf "$out"

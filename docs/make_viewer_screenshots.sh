#!/usr/bin/env bash
# Regenerate the viewer screenshots of docs/viewer.md (needs chromium; run from the repository).
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
python -m urdf_accuracy view robots/pallet_changer.urdf --errors robots/pallet_changer_errors.toml \
  --html "$out/pallet_changer.html" >/dev/null
python -m urdf_accuracy view robots/vmc_3axis.urdf --errors robots/vmc_3axis_errors.toml \
  --q X=150mm --q Y=-80mm --q Z=200mm --html "$out/vmc_3axis.html" >/dev/null
for name in pallet_changer vmc_3axis; do
  chromium --headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run \
    --disable-component-update --disable-sync --user-data-dir="$out/profile-$name" \
    --use-angle=swiftshader --enable-unsafe-swiftshader --window-size=1400,860 \
    --virtual-time-budget=1500 --screenshot="docs/viewer_$name.png" "file://$out/$name.html" \
    >/dev/null 2>&1
done
rm -rf "$out"
echo "wrote docs/viewer_pallet_changer.png docs/viewer_vmc_3axis.png"

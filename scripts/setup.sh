#!/usr/bin/env bash
# One-step, idempotent setup: virtualenv, pinned packages, colcon build of ros2_ws, the basesense command.
# A second run only rebuilds the workspace (seconds).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/.venv"
py=${PYTHON:-python3.11}
command -v "$py" >/dev/null || py=python3

if [ ! -x "$venv/bin/python" ]; then
  echo "[setup] creating virtualenv $venv"
  "$py" -m venv "$venv"
fi
stamp="$venv/.requirements.sha256"
want=$(cat "$root/requirements.txt" "$root/requirements-lock.txt" | sha256sum | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "[setup] installing pinned packages (about a minute on a fresh machine)"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$root/requirements.txt" -c "$root/requirements-lock.txt"
  echo "$want" > "$stamp"
fi

echo "[setup] building the colcon workspace ros2_ws/"
mkdir -p "$root/ros2_ws"
cd "$root/ros2_ws"
"$venv/bin/colcon" --log-base log build --base-paths ../src --build-base build --install-base install \
  --symlink-install >build.log 2>&1 \
  || { cat build.log; echo "[setup] colcon build failed"; exit 1; }

# The basesense command, on PATH in the venv, runs with the workspace sourced.
cat > "$venv/bin/basesense" <<WRAP
#!/usr/bin/env bash
. "$root/scripts/env.sh"
exec "$venv/bin/python" -m basesense.cli "\$@"
WRAP
chmod +x "$venv/bin/basesense"
# Sourcing the venv also sources the workspace.
grep -q "basesense-env" "$venv/bin/activate" || \
  echo ". \"$root/scripts/env.sh\"  # basesense-env" >> "$venv/bin/activate"

. "$root/scripts/env.sh"
"$venv/bin/python" - <<'PY'
from ament_index_python.packages import get_package_prefix
for pkg in ("basesense_io", "arm_description", "basesense_ros", "ft_estimator", "joint_controllers", "force_control", "identification",
            "fault_injection", "contact_sensing", "arm_sim", "experiments", "basesense"):
    get_package_prefix(pkg)
print("[setup] ok: every basesense package is in the ament index")
PY

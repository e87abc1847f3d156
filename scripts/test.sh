#!/usr/bin/env bash
# The test command of the project: `bash scripts/test.sh`.
# Installs what the cross-validation tests need when it is missing (the reference codes lmp and
# liggghts from Debian, and a Python venv with OVITO for the dump-opens-in-OVITO test), then runs
# every test with `cargo test --release --features mpi` (one build: without an MPI launcher the
# feature build is the serial program, and tests/mpi.rs runs it under mpirun). Exits non-zero on any failure. Installs are skipped
# when already present, so a second run goes straight to the tests.
set -euo pipefail
cd "$(dirname "$0")/.."

VENV="${CSH_DEM_TEST_VENV:-target/venv}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

apt_missing=()
command -v lmp >/dev/null 2>&1 || apt_missing+=(lammps)
command -v liggghts >/dev/null 2>&1 || apt_missing+=(liggghts)
command -v mpirun >/dev/null 2>&1 || apt_missing+=(openmpi-bin)
# the mpi crate finds Open MPI through mpicc (openmpi-bin) or pkg-config
command -v pkg-config >/dev/null 2>&1 || apt_missing+=(pkg-config)
# the `mpi` feature (tests/mpi.rs): Open MPI's headers and libclang for the mpi crate's bindgen
for pkg in libopenmpi-dev libclang-dev; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "ok installed" || apt_missing+=("$pkg")
done
# the reference codes' own example decks (tests/examples_lammps.rs, the LIGGGHTS tutorials)
[ -d /usr/share/lammps/examples ] || apt_missing+=(lammps-examples)
[ -d /usr/share/doc/liggghts/examples ] || apt_missing+=(liggghts-doc)
[ -x /usr/bin/time ] || apt_missing+=(time)
command -v python3 >/dev/null 2>&1 || apt_missing+=(python3)
if [ ! -x "$VENV/bin/python" ] && ! python3 -c 'import ensurepip, venv' >/dev/null 2>&1; then
    apt_missing+=(python3-venv)
fi
if [ ${#apt_missing[@]} -gt 0 ]; then
    echo "test.sh: installing ${apt_missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update
    $SUDO apt-get install -y --no-install-recommends "${apt_missing[@]}"
fi

if ! "$VENV/bin/python" -c 'import ovito' >/dev/null 2>&1; then
    echo "test.sh: creating $VENV with ovito"
    rm -rf "$VENV"
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check ovito
fi
# VTK itself opens the .vtp/.pvd frames (tests/vtk_check.py)
if ! "$VENV/bin/python" -c 'import vtk' >/dev/null 2>&1; then
    echo "test.sh: adding vtk to $VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check vtk
fi
export CSH_DEM_OVITO_PYTHON="$PWD/$VENV/bin/python"

# Open MPI refuses root unless told; CI runs as root. Tests run lmp on 1 and 2 ranks.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1

echo "test.sh: lmp $(command -v lmp), liggghts $(command -v liggghts), ovito via $CSH_DEM_OVITO_PYTHON"
cargo test --release --features mpi --no-fail-fast "$@"

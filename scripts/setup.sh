#!/usr/bin/env bash
# Installs the Debian packages the project needs (only those missing) and builds it in build/.
#   bash scripts/setup.sh main    what the main job runs: the compiler, the libraries and the
#                                 figure tools; builds wetsim and wetsweep only
#   bash scripts/setup.sh         everything: also the test tools (GoogleTest, Chromium, ASE,
#                                 MDAnalysis, VTK, Jupyter, a one-node Slurm) and every test
# Used by both quick-start commands; safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-all}
case "$mode" in main | all) ;; *) echo "usage: setup.sh [main]" >&2; exit 2 ;; esac

# The engine and the orchestrator: libarchive-dev and libssl-dev are wetsweep archive's zstd tar
# and SHA-256; h5py, NumPy and Matplotlib draw the figures (studies/figures.py).
packages=(g++ cmake make pkg-config libeigen3-dev libsqlite3-dev nlohmann-json3-dev libhdf5-dev
          libcli11-dev libfmt-dev libarchive-dev libssl-dev python3 python3-h5py python3-numpy
          python3-matplotlib)
# The tests: GoogleTest; procps: pgrep, which the driver tests use; python3-jsonschema: the
# schema tests (test_reference_pages.cpp); chromium: the report's test renders its page
# headless (test_html_report.cpp); ASE, MDAnalysis and VTK read `wetsim export`'s files back
# in test_export.cpp; pandas and Jupyter: the wetgranular package and the example notebook.
if [ "$mode" = all ]; then
  packages+=(libgtest-dev procps python3-jsonschema chromium python3-ase python3-mdanalysis
             python3-vtk9 python3-pandas jupyter-nbconvert python3-ipykernel python3-nbclient)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$mode" = main ]; then
  # Tests stay as they were configured (a build folder set up for them keeps them); a fresh
  # one is configured without them, so GoogleTest is not needed.
  testing=OFF
  if grep -qs '^BUILD_TESTING:BOOL=ON' build/CMakeCache.txt; then testing=ON; fi
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=$testing > /dev/null
  cmake --build build -j "$(nproc)" --target wetsim wetsweep
  exit 0
fi

# The one-node Slurm cluster of the Slurm tests (munge, slurmctld, slurmd, slurm-client; their
# package scripts are kept from starting daemons).
bash scripts/slurm_cluster.sh install

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON > /dev/null
cmake --build build -j "$(nproc)"

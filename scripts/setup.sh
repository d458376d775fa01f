#!/usr/bin/env bash
# Installs the Debian packages the project needs (only those missing) and builds it in build/.
# Used by both quick-start commands; safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake make pkg-config libeigen3-dev libsqlite3-dev nlohmann-json3-dev libhdf5-dev
          libgtest-dev libcli11-dev libfmt-dev libarchive-dev libssl-dev python3 python3-h5py python3-numpy
          python3-matplotlib python3-jsonschema procps chromium
          python3-ase python3-mdanalysis python3-vtk9 python3-pandas
          jupyter-nbconvert python3-ipykernel python3-nbclient)
# libarchive-dev and libssl-dev: wetsweep archive's zstd tar and SHA-256; procps: pgrep, which the driver tests use; python3-jsonschema: the schema tests
# (test_reference_pages.cpp); chromium: the report's test renders its page headless
# (test_html_report.cpp); ASE, MDAnalysis and VTK read `wetsim export`'s files back in
# test_export.cpp; pandas and Jupyter: the wetgranular package and the example notebook.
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

# The one-node Slurm cluster of the Slurm tests (munge, slurmctld, slurmd, slurm-client; their
# package scripts are kept from starting daemons).
bash scripts/slurm_cluster.sh install

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$(nproc)"

"""What `wetsweep results STUDY --json` says about a study, for the analysis scripts beside this
file (studies/large_L/arrest_times.py, studies/time_step/arrested_heating.py): one place that runs wetsweep and
turns its failures into an error that names the tool, the study and the reason."""
import json
import subprocess
import sys


def study_results(tool, wetsweep, db, study):
    """The parsed JSON of `wetsweep --db DB results STUDY --json`; exits naming `tool` on failure."""
    try:
        p = subprocess.run([wetsweep, "--db", db, "results", study, "--json"],
                           capture_output=True, text=True)
    except OSError as e:
        sys.exit(f"{tool}: cannot run {wetsweep}: {e.strerror} (build it, or give --wetsweep)")
    if p.returncode != 0:
        sys.exit(f"{tool}: {wetsweep} results {study} failed (exit {p.returncode}): "
                 f"{(p.stderr or p.stdout).strip()}")
    try:
        return json.loads(p.stdout[p.stdout.index("{"):])
    except ValueError as e:
        sys.exit(f"{tool}: {wetsweep} results {study} printed no JSON ({e})")

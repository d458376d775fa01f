#include "driver/slurm/slurm_batch.h"

#include <fmt/format.h>

#include "contract/run_folder_files.h"

namespace wetsweep {

std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

namespace {

std::string command_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    if (!s.empty()) s.push_back(' ');
    s.append(shell_quote(a));
  }
  return s;
}

// What an allocation needs, the same for a run's script, an array's and a pilot allocation's
// (`nodes` nodes with one task of `cpus` CPUs on each).
std::string resource_lines(const SlurmOptions& o, int cpus, int nodes = 1) {
  std::string s = "#SBATCH --open-mode=append\n";  // every allocation's output in one worker.log
  s += fmt::format("#SBATCH --time={}\n", o.time_limit);
  s += fmt::format("#SBATCH --signal=B:USR1@{}\n", o.signal_seconds);
  s += fmt::format("#SBATCH --cpus-per-task={}\n", cpus);
  s += fmt::format("#SBATCH --ntasks={}\n", nodes);
  if (nodes > 1) s += fmt::format("#SBATCH --nodes={}\n#SBATCH --ntasks-per-node=1\n", nodes);
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.account.empty()) s += fmt::format("#SBATCH --account={}\n", o.account);
  if (!o.qos.empty()) s += fmt::format("#SBATCH --qos={}\n", o.qos);
  if (!o.memory.empty()) s += fmt::format("#SBATCH --mem={}\n", o.memory);
  for (const std::string& e : o.extra) s += fmt::format("#SBATCH {}\n", e);
  return s;
}

}  // namespace

std::string slurm_batch_script(const SlurmOptions& o, const SlurmTask& t) {
  using namespace wetcontract;
  std::string s = "#!/bin/bash\n";
  s += fmt::format("#SBATCH --job-name={}\n", t.job_name);
  s += fmt::format("#SBATCH --output={}/{}\n", t.run_dir, kWorkerLog);
  s += resource_lines(o, t.cpus);
  s += fmt::format("cd {} || exit 4\n", shell_quote(t.run_dir));
  // Slurm's warning (USR1) and scancel's TERM go to wetsim, which checkpoints and exits 75.
  // The times (unix seconds) say what an allocation cost: its start against the submission
  // the store records, and the signal against wetsim's exit (the checkpoint).
  s += "echo \"wetsweep: allocation $SLURM_JOB_ID on $(hostname) started at $(date +%s.%N)\" >&2\n";
  s += "forward() {\n  echo \"wetsweep: SIG$1 at $(date +%s.%N)\" >&2\n"
       "  kill -\"$1\" \"$pid\" 2>/dev/null\n}\n";
  s += "trap 'forward USR1' USR1\ntrap 'forward TERM' TERM\n";
  s += "if ";
  for (std::size_t i = 0; i < kCheckpointFiles.size(); ++i) {
    s += fmt::format("{}[ -e {} ]", i ? " || " : "", kCheckpointFiles[i]);
  }
  s += "; then\n";
  // No checkpoint: what an attempt left before its first one is of no use.
  s += fmt::format("  {} &\nelse\n  rm -f {} {} {} {}\n  {} &\nfi\n", command_line(t.resume_argv),
                   kSpecFile, kRunFile, kRunFileTmp, kProgressFile, command_line(t.fresh_argv));
  // A trapped signal ends `wait` early: wait again until wetsim itself has ended.
  s += "pid=$!\nwhile :; do\n  wait \"$pid\"\n  rc=$?\n  kill -0 \"$pid\" 2>/dev/null || "
       "break\ndone\n";
  s += "echo \"wetsweep: allocation $SLURM_JOB_ID on $(hostname): wetsim exited $rc at "
       "$(date +%s.%N)\" >&2\n";
  s += "exit $rc\n";
  return s;
}

std::string slurm_array_script(const SlurmOptions& o, const SlurmArray& a) {
  std::string s = "#!/bin/bash\n";
  s += fmt::format("#SBATCH --job-name={}\n", a.job_name);
  s += fmt::format("#SBATCH --array=0-{}%{}\n", a.tasks - 1, o.throttle);
  s += fmt::format("#SBATCH --output={}/tasks/%a/{}\n", a.folder, wetcontract::kWorkerLog);
  s += resource_lines(o, a.cpus);
  // exec: the run's script becomes the batch shell, which Slurm's warning signal reaches.
  s += fmt::format("exec /bin/bash {}/tasks/\"$SLURM_ARRAY_TASK_ID\"/{}\n", shell_quote(a.folder),
                   wetcontract::kSlurmScriptFile);
  return s;
}

std::string slurm_pilot_script(const SlurmOptions& o, const SlurmPilotAllocation& a) {
  const SlurmPack& p = o.pack;
  std::string s = "#!/bin/bash\n";
  s += fmt::format("#SBATCH --job-name={}\n", a.job_name);
  s += fmt::format("#SBATCH --output={}/%j.log\n", a.log_folder);
  s += resource_lines(o, p.cpus, p.nodes);
  s += "echo \"wetsweep: allocation $SLURM_JOB_ID on $SLURM_JOB_NODELIST started at $(date +%s.%N)\" "
       ">&2\n";
  // Slurm's warning goes to this shell (B:), which passes it to srun, which passes it to each
  // node's pilot; scancel's TERM the same way.
  s += "forward() {\n  echo \"wetsweep: SIG$1 at $(date +%s.%N)\" >&2\n"
       "  kill -\"$1\" \"$pid\" 2>/dev/null\n}\n";
  s += "trap 'forward USR1' USR1\ntrap 'forward TERM' TERM\n";
  std::vector<std::string> pilot = {a.wetsweep,
                                    "pilot",
                                    "--pool",
                                    a.pool,
                                    "--cpus",
                                    std::to_string(p.cpus),
                                    "--walltime",
                                    std::to_string(a.walltime_seconds),
                                    "--signal-seconds",
                                    std::to_string(o.signal_seconds),
                                    "--idle-seconds",
                                    std::to_string(p.idle_seconds)};
  if (p.start_late) pilot.push_back("--start-late");
  s += fmt::format("srun --ntasks-per-node=1 --cpus-per-task={} {} &\n", p.cpus,
                   command_line(pilot));
  s += "pid=$!\nwhile :; do\n  wait \"$pid\"\n  rc=$?\n  kill -0 \"$pid\" 2>/dev/null || "
       "break\ndone\n";
  s += "echo \"wetsweep: allocation $SLURM_JOB_ID: pilots ended ($rc) at $(date +%s.%N)\" >&2\n";
  s += "exit $rc\n";
  return s;
}

}  // namespace wetsweep

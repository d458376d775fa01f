#include "driver/slurm_queue.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "driver/command.h"
#include "driver/executor.h"

namespace wetsweep {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

// "75:0" -> code 75, signal 0; junk reads as 0:0.
void read_exit_code(const std::string& v, JobEnd& e) {
  const auto colon = v.find(':');
  try {
    e.exit_code = std::stoi(v.substr(0, colon));
    if (colon != std::string::npos) e.signal = std::stoi(v.substr(colon + 1));
  } catch (const std::exception&) {
    e.exit_code = e.signal = 0;
  }
}

bool still_queued(const std::string& state) {
  return state.empty() || state == "PENDING" || state == "RUNNING" || state == "COMPLETING" ||
         state == "CONFIGURING" || state == "REQUEUED" || state == "RESIZING" ||
         state == "SUSPENDED" || state == "REQUEUE_HOLD" || state == "REQUEUE_FED";
}

// squeue -u takes a name or a uid; the uid needs no lookup.
std::string user_id() { return std::to_string(::getuid()); }

}  // namespace

std::map<std::string, QueuedTask> parse_squeue(const std::string& text) {
  std::map<std::string, QueuedTask> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto f = split(trim(line), '|');
    if (f.size() < 3 || f[0].empty()) continue;
    out[f[0]] = {f[1], f[2]};
  }
  return out;
}

std::map<std::string, JobEnd> parse_job_records(const std::string& text,
                                                const std::string& source) {
  std::map<std::string, JobEnd> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::map<std::string, std::string> kv;
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      const auto eq = w.find('=');
      if (eq != std::string::npos) kv.emplace(w.substr(0, eq), w.substr(eq + 1));
    }
    if (!kv.contains("JobId") || !kv.contains("JobState")) continue;
    JobEnd e;
    e.state = kv["JobState"];
    e.source = source;
    if (still_queued(e.state)) continue;
    read_exit_code(kv["ExitCode"], e);
    const std::string& task = kv["ArrayTaskId"];
    const bool in_array = kv.contains("ArrayJobId") && !task.empty() &&
                          task.find_first_not_of("0123456789") == std::string::npos;
    out[in_array ? kv["ArrayJobId"] + "_" + task : kv["JobId"]] = e;
  }
  return out;
}

std::map<std::string, JobEnd> parse_sacct(const std::string& text) {
  std::map<std::string, JobEnd> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto f = split(trim(line), '|');
    if (f.size() < 3 || f[0].empty()) continue;
    JobEnd e;
    e.state = f[1].substr(0, f[1].find(' '));  // "CANCELLED by 0"
    e.source = "sacct";
    if (still_queued(e.state)) continue;
    read_exit_code(f[2], e);
    out[f[0]] = e;
  }
  return out;
}

std::optional<std::string> config_value(const std::string& config_text, const std::string& key) {
  std::istringstream in(config_text);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos || trim(line.substr(0, eq)) != key) continue;
    return trim(line.substr(eq + 1));
  }
  return std::nullopt;
}

bool ended_by_cluster(const std::string& state) {
  for (const char* s :
       {"CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "BOOT_FAIL", "DEADLINE"}) {
    if (state == s) return true;
  }
  return false;
}

std::map<std::string, QueuedTask> SlurmCluster::queued() const {
  const CommandOutput o = run_command({"squeue", "-h", "-r", "-u", user_id(), "-o", "%i|%T|%j"});
  if (!o.ok()) throw ExecutorError(o.failure("squeue"));
  return parse_squeue(o.out);
}

std::map<std::string, JobEnd> SlurmCluster::ends(const std::vector<std::string>& jobs) const {
  std::map<std::string, JobEnd> found;
  if (jobs.empty()) return found;
  auto missing = [&] {
    std::vector<std::string> m;
    for (const std::string& j : jobs) {
      if (!found.contains(j)) m.push_back(j);
    }
    return m;
  };
  // scontrol keeps a finished job for MinJobAge seconds; one call lists them all.
  const CommandOutput sc = run_command({"scontrol", "show", "job", "-o"});
  if (sc.ok()) found = parse_job_records(sc.out, "scontrol");
  if (!missing().empty()) {
    std::string list;
    for (const std::string& j : missing()) list += (list.empty() ? "" : ",") + j;
    // Where accounting is off, sacct fails ("accounting storage is disabled"): no record.
    const CommandOutput sa =
        run_command({"sacct", "-X", "-n", "-P", "-o", "JobID,State,ExitCode", "-j", list});
    if (sa.ok()) found.merge(parse_sacct(sa.out));
  }
  if (!missing().empty()) {
    const std::string cfg = config();
    const auto type = config_value(cfg, "JobCompType");
    const auto loc = config_value(cfg, "JobCompLoc");
    if (type && type->find("filetxt") != std::string::npos && loc) {
      std::ifstream f(*loc);  // readable where the driver shares the controller's disk
      std::stringstream text;
      text << f.rdbuf();
      for (auto& [job, e] : parse_job_records(text.str(), "jobcomp")) found.emplace(job, e);
    }
  }
  std::map<std::string, JobEnd> out;
  for (const std::string& j : jobs) {
    if (found.contains(j)) out[j] = found[j];
  }
  return out;
}

std::string SlurmCluster::submit(const std::vector<std::string>& args,
                                 const std::string& script) const {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back(script);
  const CommandOutput o = run_command(argv);
  if (!o.ok()) throw ExecutorError(o.failure("sbatch " + script));
  // --parsable prints "jobid" or "jobid;cluster".
  const std::string id = trim(o.out).substr(0, trim(o.out).find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw ExecutorError(
        fmt::format("sbatch {}: no job id in its answer '{}'", script, trim(o.out)));
  }
  return id;
}

std::string SlurmCluster::config() const {
  if (config_.empty()) {
    const CommandOutput o = run_command({"scontrol", "show", "config"});
    if (!o.ok()) throw ExecutorError(o.failure("scontrol show config"));
    config_ = o.out;
  }
  return config_;
}

int SlurmCluster::max_array_size() const {
  const auto v = config_value(config(), "MaxArraySize");
  try {
    return v ? std::max(1, std::stoi(*v)) : 1001;  // 1001: Slurm's default
  } catch (const std::exception&) {
    return 1001;
  }
}

}  // namespace wetsweep

#include "io/run_folder.h"

#include <fmt/format.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "contract/exit_codes.h"
#include "contract/progress_document.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "engine/engine.h"
#include "io/checkpoint.h"
#include "io/file_util.h"
#include "io/folder_lock.h"
#include "io/h5_run_file.h"
#include "io/prepared_state.h"
#include "io/progress_line.h"
#include "io/result_json.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;
using namespace wetcontract;  // the run folder's files and wetsim's exit codes

std::atomic<int> g_signal{0};
constexpr std::uint64_t kPauseCheck = 64;  // steps between looks at signals and the clock

void on_signal(int sig) { g_signal.store(sig); }

struct Paths {
  explicit Paths(const std::string& d)
      : dir(d),
        spec((fs::path(d) / kSpecFile).string()),
        h5((fs::path(d) / kRunFile).string()),
        result((fs::path(d) / kResultFile).string()),
        progress((fs::path(d) / kProgressFile).string()) {}
  std::string dir, spec, h5, result, progress;
};

// Writes the buffered rows to run.h5, then the checkpoint, in that order: the checkpoint's
// row counts then never exceed what run.h5 holds.
// `file` = nullptr: the rotating checkpoint; else that one file (the continuation state).
void save(State& s, const Paths& p, std::uint64_t hash, double& session_wall,
          const char* file = nullptr) {
  s.wall_seconds += session_wall;
  session_wall = 0;
  s.written = h5_append(p.h5, s.pending, s.written);
  s.pending.clear();
  if (file) {
    write_state_file(p.dir, file, s, hash);
  } else {
    write_checkpoint(p.dir, s, hash);
  }
}

// Advisory, so not fsynced: a torn or stale progress.json costs nothing.
void write_progress(const Paths& p, const Engine& e, std::uint64_t first_step,
                    std::uint64_t planned, double session_seconds,
                    const wetcontract::BuildRecord& build) {
  const State& s = e.state();
  const double rate =
      session_seconds > 0 ? static_cast<double>(s.step - first_step) / session_seconds : 0.0;
  const double left = planned > s.step ? static_cast<double>(planned - s.step) : 0.0;
  const bool forcing = s.phase == Phase::kForcing || s.phase == Phase::kDone;
  wetcontract::ProgressDocument d;
  d.step = s.step;
  d.planned_steps = planned;
  d.phase = static_cast<int>(s.phase);
  d.forcing_time = forcing ? static_cast<double>(s.step - s.forcing_start) * e.dt() : 0.0;
  d.forcing_step = static_cast<std::int64_t>(s.forcing_index);
  d.forcing_steps = static_cast<std::int64_t>(e.plan().size());
  d.F_e = forcing ? e.environment().F_e : 0.0;
  d.particle_steps_per_second = rate * static_cast<double>(s.size());
  d.eta_seconds_at_most = rate > 0 ? left / rate : -1.0;
  d.updated =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  d.build = build;
  const nlohmann::json j = wetcontract::write_document(d);
  const std::string tmp = p.progress + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump() << "\n";
    if (!out) return;
  }
  std::error_code ec;
  fs::rename(tmp, p.progress, ec);
}

// Said even with --quiet: a run held to fewer cores than its threads (taskset, a Slurm task
// with fewer CPUs, an old driver's --jobs 1) is slow for its whole life: its threads share a
// core, and OpenMP, seeing fewer cores than threads when it starts, throttles its spin-waits.
void warn_if_threads_exceed_cores(int threads) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return;
  const int cores = CPU_COUNT(&set);
  if (threads > cores) {
    std::cerr << fmt::format(
        "wetsim: numerics.threads is {} but this process may run on {} core(s) (its affinity "
        "mask): its threads share them, and the run is slower than on {} threads' cores\n",
        threads, cores, threads);
  }
}

int drive(Engine& e, const Paths& p, const std::string& hash_hex, std::uint64_t hash,
          const RunOptions& opt) {
  warn_if_threads_exceed_cores(e.spec().numerics.threads);
  using Clock = std::chrono::steady_clock;
  const double every = e.spec().checkpoint.every_seconds;
  auto session_start = Clock::now();
  auto last_save = session_start;
  double session_wall = 0;
  auto account = [&] {
    const auto now = Clock::now();
    session_wall += std::chrono::duration<double>(now - session_start).count();
    session_start = now;
  };
  bool interrupt = false;
  const auto drive_start = session_start;
  auto last_progress = session_start;
  auto since_start = [&] {
    return std::chrono::duration<double>(Clock::now() - drive_start).count();
  };
  const std::uint64_t first_step = e.state().step;
  const std::uint64_t planned = e.planned_steps();
  const wetcontract::BuildRecord build = session_build(e, opt.build);
  ProgressLine line(opt.progress_lines_every, opt.quiet);
  // The state before the last fixed step's verdict, for a longer trial to go on from.
  e.set_before_last_verdict([&](State& s) {
    account();
    save(s, p, hash, session_wall, kContinuationFile);
  });
  auto should_pause = [&] {
    if (e.state().step % kPauseCheck != 0) return false;  // keeps the clock off the hot path
    if (g_signal.load() != 0) return interrupt = true;
    line.update(e, first_step, since_start());
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() >= opt.progress_every) {
      write_progress(p, e, first_step, planned, since_start(), build);
      last_progress = now;
    }
    if (opt.interrupt_after_steps > 0 && e.state().step >= opt.interrupt_after_steps) {
      return interrupt = true;
    }
    return std::chrono::duration<double>(Clock::now() - last_save).count() >= every;
  };
  try {
    for (;;) {
      const Engine::Stop stop = e.advance(should_pause);
      account();
      const auto save_start = Clock::now();
      save(e.state(), p, hash, session_wall);
      last_save = Clock::now();
      const double save_seconds = std::chrono::duration<double>(last_save - save_start).count();
      write_progress(p, e, first_step, planned, since_start(), build);
      line.clear();
      if (stop == Engine::Stop::kDone) break;
      if (!opt.quiet) {
        std::cerr << fmt::format("wetsim: checkpoint at step {} in {} ({:.4f} s)\n", e.state().step,
                                 p.dir, save_seconds);
      }
      if (interrupt) {
        std::cerr << fmt::format(
            "wetsim: interrupted{}; checkpoint written at step {}. Resume with: wetsim run "
            "--resume {}\n",
            g_signal.load() ? fmt::format(" by signal {}", g_signal.load()) : "", e.state().step,
            p.dir);
        return kExitInterrupted;
      }
    }
  } catch (const InstabilityError& err) {
    line.clear();
    std::cerr << "wetsim: " << err.what() << "\n";
    // Keep what was measured up to here for diagnosis; no checkpoint of a broken state.
    try {
      e.state().written = h5_append(p.h5, e.state().pending, e.state().written);
    } catch (const std::exception&) {
    }
    write_file_atomically(p.result, failure_json(e, hash_hex, err.what(), kExitUnstable, build).dump(2));
    return kExitUnstable;
  }
  const nlohmann::json result = result_json(e, hash_hex, build);
  write_file_atomically(p.result, result.dump(2));
  if (!opt.quiet) {
    std::cerr << fmt::format("wetsim: finished: {}; {}\n",
                             wetcontract::describe_outcome(wetcontract::read_result(result, p.result)),
                             p.result);
  }
  return kExitOk;
}

// The spec of `longer` with its final stage's duration set to that of `shorter`: equal to
// `shorter` exactly when the two differ only there.
bool differs_only_in_final_duration(RunSpec longer, const RunSpec& shorter) {
  if (longer.forcing.stages.empty() || shorter.forcing.stages.empty()) return false;
  longer.forcing.stages.back().duration = shorter.forcing.stages.back().duration;
  return longer == shorter;
}

// --continue-from SRC: restores SRC's continuation state into `e` and writes this run's
// spec.json and run.h5 from SRC's. A spec that is not such a continuation is bad input (exit
// 2); a missing or corrupt continuation state only costs time: false, and the run starts
// from the beginning (the same bits, since a continuation is exact).
bool continue_run(Engine& e, const RunSpec& spec, const std::string& canonical, const Paths& p,
                  const std::string& source) {
  const Paths src(source);
  const RunSpec shorter = spec_from_file(src.spec);
  if (!differs_only_in_final_duration(spec, shorter) ||
      spec.forcing.stages.back().schedule != "fixed" ||
      spec.forcing.stages.back().duration < 2 * shorter.forcing.stages.back().duration) {
    throw SpecError(fmt::format(
        "--continue-from {}: this spec must be that run's with only its final fixed step at "
        "least twice as long ({} tau there)",
        source, shorter.forcing.stages.back().duration));
  }
  const std::string file = (fs::path(source) / kContinuationFile).string();
  try {
    LoadedCheckpoint c = read_checkpoint(file, spec_hash(shorter));
    e.restore(std::move(c.state), c.bridges);
    e.continue_longer();
    h5_continue_run_file(src.h5, p.h5, e.state().written, canonical);
  } catch (const std::exception& err) {  // CheckpointError, H5Error, a state not at the end
    std::cerr << fmt::format("wetsim: cannot continue from {} ({}); running from the start\n", file,
                             err.what());
    std::error_code ec;
    fs::remove(p.h5, ec);
    return false;
  }
  write_file_atomically(p.spec, spec_to_json(spec).dump(2) + "\n");
  std::cerr << fmt::format("wetsim: run {} continues {} at step {}\n", spec_hash_hex(spec), source,
                           e.state().step);
  return true;
}

// --prepared-dir: starts `e` from the stored packing of its preparation (true), or arranges for
// the packing to be stored when its preparation ends (false: prepare afresh). A packing that
// cannot be stored only costs the next run its preparation.
bool start_prepared(Engine& e, const RunSpec& spec, const RunOptions& opt) {
  if (opt.prepared_dir.empty() || !preparation_is_shared(spec)) return false;
  std::string why;
  if (auto c = read_prepared(opt.prepared_dir, spec, &why)) {
    e.start_from_prepared(std::move(c->state), c->bridges);
    if (!opt.quiet) std::cerr << fmt::format("wetsim: starts from the prepared packing {}\n", c->file);
    return true;
  }
  if (why.find("not prepared yet") == std::string::npos) {
    std::cerr << fmt::format("wetsim: {}; preparing afresh\n", why);
  }
  const std::string dir = opt.prepared_dir;
  e.set_on_prepared([dir, spec](State& s) {
    const RowCounts& w = s.written;  // a packing with rows before the forcing is not shared
    if (!s.pending.empty() || w.series + w.steps + w.snapshots > 0) return;
    try {
      write_prepared(dir, spec, s);
    } catch (const std::exception& err) {
      std::cerr << fmt::format("wetsim: cannot store the prepared packing ({})\n", err.what());
    }
  });
  return false;
}

}  // namespace

void install_checkpoint_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) {
    sigaction(sig, &sa, nullptr);
    sigaddset(&set, sig);
  }
  sigprocmask(SIG_UNBLOCK, &set, nullptr);  // an inherited mask must not hide them
}

int run_new(const std::string& spec_path, const std::string& out_dir, const RunOptions& opt) {
  const RunSpec spec = spec_from_file(spec_path);  // SpecError: exit 2 in main
  const std::string canonical = canonical_spec_string(spec);
  const Paths p(out_dir);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir + ": cannot create the run folder: " + ec.message());
  const FolderLock lock(out_dir);  // before anything in the folder is read
  if (fs::exists(p.spec)) {
    const RunSpec existing = spec_from_file(p.spec);
    if (canonical_spec_string(existing) == canonical) {
      throw SpecError(
          fmt::format("{} already holds this run; continue it with: wetsim run "
                      "--resume {}",
                      out_dir, out_dir));
    }
    throw SpecError(
        fmt::format("{} holds another run (its spec.json differs); choose another "
                    "--out folder",
                    out_dir));
  }
  if (!opt.continue_from.empty()) {
    Engine c(spec);
    if (continue_run(c, spec, canonical, p, opt.continue_from)) {
      return drive(c, p, spec_hash_hex(spec), spec_hash(spec), opt);
    }
  }
  // A fresh engine: a failed continuation may have restored part of another state into its own.
  Engine e(spec);
  if (spec.preparation.protocol == "snapshot") {
    StoredSnapshot snap;
    try {
      // A relative path is relative to the spec file's folder: the driver writes
      // "../<parent run>/run.h5" into a run folder's request.json, which then holds wherever
      // the store moves.
      fs::path file = spec.preparation.snapshot_file;
      if (file.is_relative()) file = fs::absolute(spec_path).parent_path() / file;
      snap = h5_read_snapshot(file.string(), spec.preparation.snapshot_frame);
    } catch (const H5Error& err) {
      throw SpecError(fmt::format("spec: preparation.snapshot_file: {}", err.what()));
    }
    e.initialise_from_snapshot(snap);
  } else if (!start_prepared(e, spec, opt)) {
    e.initialise();
  }
  write_file_atomically(p.spec, spec_to_json(spec).dump(2) + "\n");
  h5_create_run_file(p.h5, e.header(canonical));
  if (!opt.quiet) {
    std::cerr << fmt::format("wetsim: run {} in {}: N = {}, phi = {:.4f}, dt = {}, {}\n",
                             spec_hash_hex(spec), out_dir, e.state().size(), e.phi_actual(), e.dt(),
                             spec.numerics.integrator);
  }
  return drive(e, p, spec_hash_hex(spec), spec_hash(spec), opt);
}

int run_resume(const std::string& dir, const RunOptions& opt) {
  const Paths p(dir);
  if (!fs::exists(p.spec)) throw IoError(p.spec + ": missing; is " + dir + " a run folder?");
  const FolderLock lock(dir);  // before the checkpoints are read and run.h5 is cut
  const RunSpec spec = spec_from_file(p.spec);
  const std::uint64_t hash = spec_hash(spec);
  std::vector<std::string> refused;
  LoadedCheckpoint c = load_latest_checkpoint(dir, hash, refused);
  for (const auto& r : refused) std::cerr << "wetsim: " << r << "; trying an older one\n";
  Engine e(spec);
  e.restore(std::move(c.state), c.bridges);
  // run.h5 may hold rows written after this checkpoint (a crash between the two writes, or
  // an older checkpoint chosen): cut them so the file matches the state exactly.
  h5_truncate(p.h5, e.state().written);
  // Said even with --quiet: a worker log should show where every attempt began.
  std::cerr << fmt::format("wetsim: resuming {} from {} at step {}\n", dir, c.file, e.state().step);
  return drive(e, p, spec_hash_hex(spec), hash, opt);
}

}  // namespace wetsim

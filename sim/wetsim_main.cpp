// wetsim: runs ONE simulation of a sheared wet granulate (docs/architecture.md).
//   wetsim run SPEC.json --out DIR     a new run
//   wetsim run --resume DIR            continue from DIR's newest valid checkpoint
//   wetsim inspect DIR|FILE            verify checksums, print a summary
//   wetsim spec SPEC.json | --batch    canonical spec, hash (the run id), disks, planned steps
//   wetsim spec --schema               the JSON Schema of a spec
//   wetsim formats                     the JSON Schemas of the run-folder documents
//   wetsim series DIR [--steps]        the time series (or forcing steps) as CSV
//   wetsim export DIR --format F       snapshots as extended XYZ, LAMMPS dump, VTK; series CSV
//   wetsim strip RUN.h5 --out FILE     a copy of run.h5 without its snapshot frames
//   wetsim bench                       particle-steps per second
//   wetsim bench checkpoint            checkpoint write time against run.h5 size
//   wetsim bench floor                 the pair law's arithmetic alone, per pair and lane group
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/usage.h"
#include "contract/exit_codes.h"
#include "io/checkpoint.h"
#include "io/file_util.h"
#include "io/h5_run_file.h"
#include "io/run_folder.h"
#include "spec/spec_json.h"
#include "spec/variants.h"
#include "tools/accuracy_ladder.h"
#include "tools/arithmetic_floor.h"
#include "tools/bench.h"
#include "tools/build_info.h"
#include "tools/checkpoint_bench.h"
#include "tools/document_schemas.h"
#include "tools/export_command.h"
#include "tools/inspect.h"
#include "tools/series_command.h"
#include "tools/spec_command.h"

int main(int argc, char** argv) {
  using namespace wetsim;
  using namespace wetcontract;  // exit codes
  CLI::App app{
      "wetsim: one run of sheared bidisperse wet disks (capillary bridges, cosine "
      "body force)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", wetcli::version_text("wetsim", wetsim::kernels_text()),
                       "the version, the git commit, the build type and this CPU's pair kernels");

  auto* run = app.add_subcommand("run", "run a spec into a folder, or resume a folder");
  std::string spec_path, out_dir, resume_dir;
  RunOptions ropt;
  ropt.build = wetcli::this_build();
  run->add_option("spec", spec_path, "run specification (JSON)");
  run->add_option("--out", out_dir, "run folder to create");
  run->add_option("--resume", resume_dir, "run folder to continue from its last checkpoint");
  run->add_option("--interrupt-after-steps", ropt.interrupt_after_steps,
                  "fault injection for tests: checkpoint and exit 75 at this step");
  run->add_flag("--quiet", ropt.quiet, "no progress lines");
  run->add_option("--continue-from", ropt.continue_from,
                  "a run folder whose final fixed step this run lengthens (at least doubles): "
                  "go on from its continuation.bin");
  run->add_option("--prepared-dir", ropt.prepared_dir,
                  "folder of prepared packings shared by runs of one preparation (protocol I "
                  "or II): start from this spec's if it is there, else prepare and store it");
  run->add_option("--progress-every", ropt.progress_every,
                  "seconds between updates of DIR/progress.json (default 5)");
  run->add_option("--progress", ropt.progress_lines_every,
                  "seconds between progress lines on stderr when it is not a terminal (default "
                  "60; a terminal's line is redrawn every second)");

  auto* insp = app.add_subcommand("inspect", "verify and summarise a run folder or file");
  std::string insp_path;
  insp->add_option("path", insp_path, "run folder, checkpoint file or run.h5")->required();
  bool insp_partial = false;
  insp->add_flag("--partial", insp_partial,
                 "a run folder that has not ended: verify what it holds, require nothing");

  auto* spec = app.add_subcommand("spec", "print the canonical spec and its hash");
  std::string spec_only;
  bool batch = false;
  spec->add_option("spec", spec_only, "run specification (JSON)");
  spec->add_flag("--batch", batch,
                 "read one JSON spec per line on stdin, write one JSON answer per line");
  bool schema = false;
  spec->add_flag("--schema", schema,
                 "print the JSON Schema (draft 2020-12) of a spec: every key with its type, range, "
                 "default, unit and meaning");

  auto* series = app.add_subcommand(
      "series", "a run's time series (or --steps: its forcing steps) as CSV, units on a comment line");
  std::string series_path;
  bool series_steps = false;
  series->add_option("path", series_path, "run folder or run.h5")->required();
  series->add_flag("--steps", series_steps, "the forcing steps instead of the time series");

  auto* export_cmd = app.add_subcommand(
      "export",
      "a run's snapshots for OVITO, ParaView, ASE and MDAnalysis (extended XYZ, LAMMPS dump, "
      "VTK with the capillary bridges as lines) and its time series as CSV, into one folder");
  ExportOptions eopt;
  export_cmd->add_option("path", eopt.run, "run folder or run.h5")->required();
  export_cmd
      ->add_option("--format", eopt.formats,
                   "xyz, lammps, vtk, csv or all (repeat it; series.csv comes with each)")
      ->required()
      ->check(CLI::IsMember(kExportFormats));
  auto* frames_opt = export_cmd->add_option(
      "--frames", eopt.frames,
      "which snapshot frames: all (default), I, I:J or I:J:K (J excluded; negative from the end)");
  export_cmd
      ->add_option("--time", eopt.time_range,
                   "the frames from time T0 to T1 in tau (both included; T0: or :T1)")
      ->excludes(frames_opt);
  export_cmd->add_option("--out", eopt.out, "the folder to write (default: RUN_DIR/export)");

  auto* strip = app.add_subcommand(
      "strip",
      "a copy of a finished run's run.h5 without its snapshot frames (time series, steps and "
      "profiles kept value for value), for small archives (wetsweep archive --without-snapshots)");
  std::string strip_in, strip_out;
  strip->add_option("file", strip_in, "the run.h5 to copy")->required();
  strip->add_option("--out", strip_out, "the file to write (must not exist)")->required();

  auto* formats = app.add_subcommand(
      "formats",
      "print the JSON Schemas of result.json, progress.json and spec --batch's answers");

  auto* bench_cmd = app.add_subcommand("bench", "particle-steps per second on the test scenes");
  BenchOptions bopt;
  bench_cmd->add_option("--L", bopt.sizes, "box sizes")->delimiter(',');
  bench_cmd
      ->add_option("--integrator", bopt.integrator,
                   fmt::format("{}", fmt::join(wetsim::kIntegratorNames, " or ")))
      ->check(CLI::IsMember(std::vector<std::string>(wetsim::kIntegratorNames.begin(),
                                                     wetsim::kIntegratorNames.end())));
  bench_cmd->add_option("--particle-steps", bopt.particle_steps, "timed work per scene");
  bench_cmd->add_option("--skin", bopt.skin, "numerics.skin of every scene")
      ->check(CLI::Range(0.01, 2.0));
  bench_cmd
      ->add_option("--threads", bopt.threads,
                   "numerics.threads of every scene (a list: one row each)")
      ->check(CLI::Range(1, 256));
  bench_cmd->add_option("--warmup", bopt.warmup_tau, "tau of forcing before timing");
  bench_cmd
      ->add_option("--bridge-events", bopt.bridge_events,
                   "numerics.bridge_events of the capillary scenes (a list: one row each)")
      ->delimiter(',')
      ->check(CLI::IsMember({"exact", "step"}));
  bench_cmd
      ->add_option("--pair-kernel", bopt.pair_kernels,
                   "numerics.pair_kernel of every scene (a list: one row each); full-avx512, "
                   "full-avx2 and full-scalar hold the full kernel to those lanes")
      ->delimiter(',')
      ->check(CLI::IsMember({"half", "full", "full-avx512", "full-avx2", "full-scalar"}));
  bench_cmd->add_flag("--repulsion-all-sizes", bopt.repulsion_only_all_sizes,
                      "repulsion-only scene at every size, not only L = 40");

  auto* acc = bench_cmd->add_subcommand(
      "accuracy", "error against cost over a ladder of time steps (both integrators, exponents)");
  LadderOptions lopt;
  bool quick = false;
  acc->add_option("--dt", lopt.dts, "the ladder of time steps")->delimiter(',');
  acc->add_option("--average", lopt.average_tau, "tau of the <Delta v_y> average");
  acc->add_option("--integrators", lopt.integrators, "labels: verlet, verlet-step, gear5")
      ->delimiter(',')
      ->check(CLI::IsMember({"verlet", "verlet-step", "gear5"}));
  acc->add_option("--exponents", lopt.exponents, "repulsion exponents")
      ->delimiter(',')
      ->check(CLI::IsMember({0.5, 1.5}));
  acc->add_option("--csv", lopt.csv, "write the rows to this CSV file");
  acc->add_flag("--quick", quick, "short averages (100 tau) and three rungs: a smoke run");

  auto* ckpt = bench_cmd->add_subcommand(
      "checkpoint", "seconds per checkpoint write against run.h5's size: in place and by copy");
  CheckpointBenchOptions copt;
  ckpt->add_option("--sizes", copt.sizes_mb, "run.h5 sizes in MB")->delimiter(',');
  ckpt->add_option("--disks", copt.disks, "disks per snapshot")->check(CLI::Range(2, 100000));
  ckpt->add_option("--frames", copt.frames_per_checkpoint, "snapshots per checkpoint")
      ->check(CLI::Range(1, 100000));
  ckpt->add_option("--repeats", copt.repeats, "timings of each way per size")
      ->check(CLI::Range(1, 1000));
  ckpt->add_option("--dir", copt.dir, "folder for the scratch file");

  auto* floor_cmd = bench_cmd->add_subcommand(
      "floor", "the a = 1/2 pair law's arithmetic alone on this CPU: the floor under the kernels");
  ArithmeticFloorOptions fopt;
  floor_cmd->add_option("--seconds", fopt.seconds, "timed seconds per measurement and turn")
      ->check(CLI::Range(0.01, 60.0));
  floor_cmd->add_option("--repeats", fopt.repeats, "turns; the best is printed")
      ->check(CLI::Range(1, 100));

  app.footer(exit_code_footer(false));  // after the subcommands: only the top --help has it
  if (const int rc = wetcli::parse(app, argc, argv, "wetsim"); rc >= 0) return rc;

  try {
    if (*run) {
      install_checkpoint_signals();
      if (!resume_dir.empty()) {
        if (!spec_path.empty() || !out_dir.empty()) {
          std::cerr << "wetsim run: --resume DIR takes no spec and no --out\n";
          return kExitBadInput;
        }
        return run_resume(resume_dir, ropt);
      }
      if (spec_path.empty() || out_dir.empty()) {
        std::cerr << "wetsim run: give SPEC.json --out DIR, or --resume DIR\n";
        return kExitBadInput;
      }
      return run_new(spec_path, out_dir, ropt);
    }
    if (*insp) return inspect(insp_path, insp_partial);
    if (*series) return print_series(series_path, series_steps, std::cout);
    if (*export_cmd) return export_run(eopt, std::cerr);
    if (*strip) {
      if (std::filesystem::exists(strip_out)) {
        std::cerr << "wetsim strip: " << strip_out << ": exists already\n";
        return kExitBadInput;
      }
      h5_copy_without_snapshots(strip_in, strip_out);
      return kExitOk;
    }
    if (*formats) {
      std::cout << wetsim::document_schemas().dump(2) << std::endl;
      if (std::cout) return kExitOk;
      std::cerr << "wetsim formats: cannot write the schemas: " << std::strerror(errno) << "\n";
      return kExitIo;
    }
    if (*spec) {
      if (schema) {  // on a full disk an I/O error, not a silent success
        std::cout << wetsim::spec_schema().dump(2) << std::endl;
        if (std::cout) return kExitOk;
        std::cerr << "wetsim spec: cannot write the schema: " << std::strerror(errno) << "\n";
        return kExitIo;
      }
      if (batch) return spec_batch(std::cin, std::cout);
      if (spec_only.empty()) {
        std::cerr << "wetsim spec: give SPEC.json or --batch\n";
        return kExitBadInput;
      }
      return print_spec(spec_only);
    }
    if (*acc) {
      if (quick) {
        lopt.average_tau = 100;
        lopt.energy_tau = 5;
        lopt.warmup_tau = 50;
        lopt.dts = {2e-3, 1e-3, 5e-4};
      }
      return accuracy_ladder(lopt);
    }
    if (*ckpt) return checkpoint_bench(copt);
    if (*floor_cmd) return arithmetic_floor(fopt);
    if (*bench_cmd) return bench(bopt);
  } catch (const SpecError& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const CheckpointError& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitIo;
  } catch (const IoError& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitIo;
  } catch (const H5Error& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "wetsim: error: " << e.what() << "\n";
    return 1;
  }
  return kExitOk;
}

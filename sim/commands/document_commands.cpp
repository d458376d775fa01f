// The commands that read or describe documents: inspect a run folder or file, the canonical
// spec and its schema, a run's series, its export for other tools, a stripped run.h5, and the
// schemas of the run-folder documents.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands/command.h"
#include "contract/exit_codes.h"
#include "io/h5_run_file.h"
#include "spec/spec_json.h"
#include "tools/document_schemas.h"
#include "tools/export_command.h"
#include "tools/inspect.h"
#include "tools/series_command.h"
#include "tools/spec_command.h"

namespace wetsim {

namespace {

Command inspect_command(CLI::App& app) {
  auto* insp = app.add_subcommand("inspect", "verify and summarise a run folder or file");
  auto path = std::make_shared<std::string>();
  auto partial = std::make_shared<bool>(false);
  insp->add_option("path", *path, "run folder, checkpoint file or run.h5")->required();
  insp->add_flag("--partial", *partial,
                 "a run folder that has not ended: verify what it holds, require nothing");
  return {insp, [path, partial] { return inspect(*path, *partial); }};
}

struct SpecArguments {
  std::string spec;
  bool batch = false, schema = false;
};

Command spec_command(CLI::App& app) {
  auto* spec = app.add_subcommand("spec", "print the canonical spec and its hash");
  auto a = std::make_shared<SpecArguments>();
  spec->add_option("spec", a->spec, "run specification (JSON)");
  spec->add_flag("--batch", a->batch,
                 "read one JSON spec per line on stdin, write one JSON answer per line");
  spec->add_flag("--schema", a->schema,
                 "print the JSON Schema (draft 2020-12) of a spec: every key with its type, range, "
                 "default, unit and meaning");
  return {spec, [a] {
            if (a->schema) {  // on a full disk an I/O error, not a silent success
              std::cout << spec_schema().dump(2) << std::endl;
              return printed("spec", "the schema");
            }
            if (a->batch) return spec_batch(std::cin, std::cout);
            if (a->spec.empty()) {
              std::cerr << "wetsim spec: give SPEC.json or --batch\n";
              return wetcontract::kExitBadInput;
            }
            return print_spec(a->spec);
          }};
}

Command series_command(CLI::App& app) {
  auto* series = app.add_subcommand(
      "series", "a run's time series (or --steps: its forcing steps) as CSV, units on a comment line");
  auto path = std::make_shared<std::string>();
  auto steps = std::make_shared<bool>(false);
  series->add_option("path", *path, "run folder or run.h5")->required();
  series->add_flag("--steps", *steps, "the forcing steps instead of the time series");
  return {series, [path, steps] { return print_series(*path, *steps, std::cout); }};
}

Command export_command(CLI::App& app) {
  auto* export_cmd = app.add_subcommand(
      "export",
      "a run's snapshots for OVITO, ParaView, ASE and MDAnalysis (extended XYZ, LAMMPS dump, "
      "VTK with the capillary bridges as lines) and its time series as CSV, into one folder");
  auto eopt = std::make_shared<ExportOptions>();
  export_cmd->add_option("path", eopt->run, "run folder or run.h5")->required();
  export_cmd
      ->add_option("--format", eopt->formats,
                   "xyz, lammps, vtk, csv or all (repeat it; series.csv comes with each)")
      ->required()
      ->check(CLI::IsMember(kExportFormats));
  auto* frames_opt = export_cmd->add_option(
      "--frames", eopt->frames,
      "which snapshot frames: all (default), I, I:J or I:J:K (J excluded; negative from the end)");
  export_cmd
      ->add_option("--time", eopt->time_range,
                   "the frames from time T0 to T1 in tau (both included; T0: or :T1)")
      ->excludes(frames_opt);
  export_cmd->add_option("--out", eopt->out, "the folder to write (default: RUN_DIR/export)");
  return {export_cmd, [eopt] { return export_run(*eopt, std::cerr); }};
}

struct StripArguments {
  std::string in, out;
};

Command strip_command(CLI::App& app) {
  auto* strip = app.add_subcommand(
      "strip",
      "a copy of a finished run's run.h5 without its snapshot frames (time series, steps and "
      "profiles kept value for value), for small archives (wetsweep archive --without-snapshots)");
  auto a = std::make_shared<StripArguments>();
  strip->add_option("file", a->in, "the run.h5 to copy")->required();
  strip->add_option("--out", a->out, "the file to write (must not exist)")->required();
  return {strip, [a] {
            if (std::filesystem::exists(a->out)) {
              std::cerr << "wetsim strip: " << a->out << ": exists already\n";
              return wetcontract::kExitBadInput;
            }
            h5_copy_without_snapshots(a->in, a->out);
            return wetcontract::kExitOk;
          }};
}

Command formats_command(CLI::App& app) {
  auto* formats = app.add_subcommand(
      "formats",
      "print the JSON Schemas of result.json, progress.json and spec --batch's answers");
  return {formats, [] {
            std::cout << document_schemas().dump(2) << std::endl;
            return printed("formats", "the schemas");
          }};
}

}  // namespace

std::vector<Command> document_commands(CLI::App& app) {
  return {inspect_command(app), spec_command(app),  series_command(app),
          export_command(app),  strip_command(app), formats_command(app)};
}

}  // namespace wetsim

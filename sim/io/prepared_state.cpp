#include "io/prepared_state.h"

#include <fmt/format.h>

#include <filesystem>

#include "contract/run_folder_files.h"
#include "spec/spec_json.h"

namespace wetsim {

bool preparation_is_shared(const RunSpec& spec) {
  return spec.preparation.protocol == "I" || spec.preparation.protocol == "II";
}

std::uint64_t preparation_hash(const RunSpec& spec) {
  RunSpec p = spec;
  p.forcing = ForcingParams{};  // what the preparation never reads
  p.checkpoint = CheckpointParams{};
  return spec_hash(p);
}

std::string prepared_file_name(const RunSpec& spec) {
  return fmt::format("{:016x}{}", preparation_hash(spec), wetcontract::kPreparedSuffix);
}

std::optional<LoadedCheckpoint> read_prepared(const std::string& dir, const RunSpec& spec,
                                              std::string* why) {
  const std::string file = (std::filesystem::path(dir) / prepared_file_name(spec)).string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    *why = file + ": not prepared yet";
    return std::nullopt;
  }
  try {
    return read_checkpoint(file, preparation_hash(spec));
  } catch (const CheckpointError& e) {
    *why = e.what();
    return std::nullopt;
  }
}

void write_prepared(const std::string& dir, const RunSpec& spec, const State& s) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CheckpointError(fmt::format("{}: cannot create the folder: {}", dir, ec.message()));
  write_state_file(dir, prepared_file_name(spec).c_str(), s, preparation_hash(spec));
}

}  // namespace wetsim

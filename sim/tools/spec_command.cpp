#include "tools/spec_command.h"

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "contract/json_depth.h"
#include "engine/engine.h"
#include "spec/spec_error.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

nlohmann::json describe(const RunSpec& s) {
  const Engine e(s);
  return {{"hash", spec_hash_hex(s)},
          {"spec", spec_to_json(s)},
          {"n_disks", Engine::disk_count(s.model)},
          {"dt", e.dt()},
          {"planned_steps", e.planned_steps()}};
}

}  // namespace

int print_spec(const std::string& path) {
  const RunSpec s = spec_from_file(path);
  const nlohmann::json d = describe(s);
  std::cout << d["spec"].dump(2) << "\n"
            << "hash " << d["hash"].get<std::string>() << ", " << d["n_disks"] << " disks, dt "
            << d["dt"] << ", at most " << d["planned_steps"] << " steps\n";
  return 0;
}

int spec_batch(std::istream& in, std::ostream& out) {
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json reply;
    try {
      if (wetcontract::json_nesting_depth(line) > wetcontract::kMaxJsonDepth) {
        throw SpecError(fmt::format("spec: nests arrays and objects more than {} deep",
                                    wetcontract::kMaxJsonDepth));
      }
      reply = describe(spec_from_json(nlohmann::json::parse(line)));
    } catch (const nlohmann::json::parse_error& e) {
      reply = {{"error", std::string("spec: not valid JSON: ") + e.what()}};
    } catch (const std::exception& e) {
      reply = {{"error", e.what()}};
    }
    out << reply.dump() << "\n";
  }
  out.flush();
  return 0;
}

}  // namespace wetsim

// Garbage in, for wetsim's run specs: 10,000 mutated specs (tests/fuzz_json.h; case k is
// replayable by its index) read through spec_from_file, as `wetsim run` and `wetsim spec` read
// them. Each is accepted or refused with a SpecError; any other exception, a crash or a hang
// fails. A refusal of valid JSON names the field it is about.
#include <gtest/gtest.h>

#include <fstream>

#include "fuzz_json.h"
#include "small_runs.h"
#include "spec/spec_error.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

TEST(SpecFuzz, TenThousandBrokenSpecsAreRefusedByNameNeverACrash) {
  std::vector<nlohmann::json> seeds = {spec_to_json(RunSpec{}),
                                       spec_to_json(testing::small_ramp_spec("verlet"))};
  testing::JsonFuzzer fuzz(seeds, 20261216);
  const std::string file = testing::fresh_dir("spec_fuzz") + "/spec.json";
  int not_json = 0;
  const auto t = testing::run_fuzz<SpecError>(
      fuzz, 10000, file, [](const std::string& f) { (void)spec_from_file(f); },
      [&](std::uint64_t k, const std::string& text, const std::string& why) {
        // Valid JSON is refused at a field ("model.phi: ...", "numerics: unknown key ...")
        // or as a whole ("spec: ..."); text that is not JSON at the file.
        const bool valid_json = nlohmann::json::accept(text);
        not_json += !valid_json;
        const bool named =
            valid_json ? why.find(':') != std::string::npos : why.find(file) != std::string::npos;
        EXPECT_TRUE(named) << "case " << k << ": " << why;
        return named;
      });
  std::cout << "spec fuzz: 10000 cases: " << t.accepted << " accepted, " << t.refused - not_json
            << " refused by field, " << not_json << " not JSON\n";
  if (t.replay) return;
  EXPECT_GT(t.refused - not_json, 3000);  // the corpus reaches the validation, not only the parser
  EXPECT_GT(not_json, 500);
}

// A text nested far beyond any spec parses (the parser is iterative), but copying or printing
// it recursed once per level until the stack ran out: refused before it is parsed.
TEST(SpecFuzz, NestingBeyondTheLimitIsRefusedBeforeParsing) {
  const std::string file = testing::fresh_dir("spec_deep") + "/spec.json";
  std::ofstream(file) << R"({"model": )" << std::string(100000, '[') << "1"
                      << std::string(100000, ']') << "}";
  try {
    (void)spec_from_file(file);
    FAIL() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find(file + "\" nests arrays and objects more than 64 deep"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wetsim

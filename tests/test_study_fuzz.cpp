// Garbage in, for study definitions: 10,000 mutated studies (tests/fuzz_json.h, seeded with
// every study under studies/; case k is replayable by its index) read and expanded as `wetsweep
// launch` does before it asks wetsim about the specs. Each is accepted or refused with a
// StudyError naming the study file; any other exception, a crash, a hang or an expansion that
// runs away (a huge range, a product of axes) fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "fuzz_json.h"
#include "study/study.h"
#include "temp_dir.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;

TEST(StudyFuzz, TenThousandBrokenStudiesAreRefusedByNameNeverACrash) {
  // Every study under studies/ (its topic folders included), in a fixed order.
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(TEST_SOURCE_DIR "/../studies")) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<nlohmann::json> seeds;
  for (const fs::path& f : files) seeds.push_back(nlohmann::json::parse(std::ifstream(f)));
  ASSERT_GE(seeds.size(), 10u);
  wetsim::testing::JsonFuzzer fuzz(seeds, 20261216);
  const std::string file = wetsim::testing::fresh_test_dir("study_fuzz", "cases") + "/study.json";
  std::size_t most_runs = 0;
  const auto t = wetsim::testing::run_fuzz<StudyError>(
      fuzz, 10000, file,
      [&](const std::string& f) { most_runs = std::max(most_runs, expand(read_study(f)).size()); },
      [&](std::uint64_t k, const std::string&, const std::string& why) {
        const bool named = why.find("study " + file) != std::string::npos;
        EXPECT_TRUE(named) << "case " << k << ": " << why;
        return named;
      });
  std::cout << "study fuzz: 10000 cases: " << t.accepted << " accepted (at most " << most_runs
            << " runs), " << t.refused << " refused\n";
  if (t.replay) return;
  EXPECT_GT(t.refused, 3000);
}

}  // namespace
}  // namespace wetsweep

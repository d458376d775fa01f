// A generated corpus of bad JSON for the parsers' fuzz tests: valid seeds mutated at random
// (seeded, so a failing case can be replayed by its index), in the ways a typo, a script or a
// disk can get it wrong: a value replaced by another type, a huge or tiny or non-finite number,
// a string where a number goes ("NaN", "Infinity", "1e999"), unicode and quotes, a key removed
// or unknown or duplicated, nesting up to 200 deep (beyond the limit of 64), truncation, flipped
// bytes, binary junk, nothing.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

namespace wetsim::testing {

// The cases to run: all n, or only case K when WETGRANULAR_FUZZ_CASE=K is set (a replay).
inline std::pair<std::uint64_t, std::uint64_t> fuzz_cases(std::uint64_t n) {
  if (const char* k = std::getenv("WETGRANULAR_FUZZ_CASE")) {
    const std::uint64_t c = std::strtoull(k, nullptr, 10);
    return {c, c + 1};
  }
  return {0, n};
}

class JsonFuzzer {
 public:
  JsonFuzzer(std::vector<nlohmann::json> seeds, std::uint64_t seed)
      : seeds_(std::move(seeds)), rng_(seed), base_(seed) {}

  // Case k of the corpus (the same k gives the same text for the same seeds and seed).
  std::string text(std::uint64_t k) {
    rng_.seed(base_ ^ (k * 0x9E3779B97F4A7C15ULL));
    nlohmann::json j = seeds_[pick(seeds_.size())];
    const int structural = 1 + static_cast<int>(pick(3));
    for (int m = 0; m < structural; ++m) mutate(j);
    std::string s = j.dump();
    switch (pick(10)) {  // now and then the text itself goes wrong
      case 0:
        return s.substr(0, pick(s.size() + 1));  // truncated
      case 1:
        s[pick(s.size())] = static_cast<char>(pick(256));
        return s;  // a flipped byte
      case 2:
        return duplicate_a_key(s);
      case 3:
        return junk();
      default:
        return s;
    }
  }

 private:
  std::size_t pick(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }

  nlohmann::json nasty() {
    static const std::vector<nlohmann::json> values = {
        nullptr,
        true,
        false,
        0,
        -1,
        1,
        2,
        3,
        7,
        1000000,
        -1000000,
        2147483648LL,
        9223372036854775807LL,
        -9223372036854775807LL,
        18446744073709551615ULL,
        1e308,
        -1e308,
        1e-308,
        5e-324,
        -0.0,
        0.5,
        1e15,
        1e-15,
        "NaN",
        "nan",
        "Infinity",
        "-Infinity",
        "inf",
        "1e999",
        "",
        " ",
        "0.7",
        "x'); DROP TABLE runs;--",
        "\"quoted\"",
        "caf\u00e9 \u03c6 \u2603",
        "line\nbreak",
        "tab\there",
        std::string(10000, 'a'),
        nlohmann::json::array(),
        nlohmann::json::object(),
        {1, 2, 3},
        {{"from", 0}, {"to", 1e308}},
        {{"from", -1e308}, {"to", 1e308}, {"step", 1e-308}},
        {{"from", 0}, {"to", 1}, {"step", 0}},
        {{"from", "a"}, {"to", "b"}},
        {{"from", 1}, {"to", 100000000}}};
    if (pick(8) == 0) {  // deep nesting
      // Built as text: nesting a json value by copies would cost depth^2.
      std::string open, close;
      for (std::size_t i = 1 + pick(200); i > 0; --i) {
        const bool array = pick(2) != 0;
        open += array ? "[" : "{\"a\":";
        close += array ? "]" : "}";
      }
      return nlohmann::json::parse(open + "1" + std::string(close.rbegin(), close.rend()));
    }
    return values[pick(values.size())];
  }

  // Replaces, removes or adds at a random place of j.
  void mutate(nlohmann::json& j) {
    nlohmann::json* at = &j;
    for (int depth = 0;
         depth < 6 && (at->is_object() || at->is_array()) && !at->empty() && pick(3) != 0;
         ++depth) {
      if (at->is_object()) {
        auto it = at->begin();
        std::advance(it, static_cast<long>(pick(at->size())));
        at = &it.value();
      } else {
        at = &(*at)[pick(at->size())];
      }
    }
    if (at->is_object() && !at->empty() && pick(3) == 0) {
      auto it = at->begin();
      std::advance(it, static_cast<long>(pick(at->size())));
      at->erase(it);  // a key removed
    } else if (at->is_object() && pick(3) == 0) {
      (*at)[pick(2) ? "unknown_key" : "\u00fcnicode \"key\""] = nasty();
    } else {
      *at = nasty();
    }
  }

  static std::string duplicate_a_key(const std::string& s) {
    const auto colon = s.find("\":");
    if (colon == std::string::npos) return s;
    const auto open = s.rfind('"', colon - 1);
    const auto end = s.find_first_of(",}", colon);
    if (open == std::string::npos || end == std::string::npos) return s;
    const std::string pair = s.substr(open, end - open);
    return s.substr(0, end) + "," + pair + s.substr(end);
  }

  std::string junk() {
    switch (pick(4)) {
      case 0:
        return "";
      case 1:
        return std::string(1 + pick(10), ' ');
      case 2:
        return "\xEF\xBB\xBF{}";  // a byte-order mark
      default: {
        std::string s(1 + pick(200), '\0');
        for (char& c : s) c = static_cast<char>(pick(256));
        return s;
      }
    }
  }

  std::vector<nlohmann::json> seeds_;
  std::mt19937_64 rng_;
  std::uint64_t base_;
};

// Runs the corpus (or the one case of a replay) through `read(file)`, which throws Refusal
// when it refuses the text written to `file`; `judge(k, text, why)` checks each refusal's
// message. Any other exception fails the test, naming the case. Returns the cases accepted and
// refused; a replay prints its case's text and what it got.
struct FuzzTally {
  int accepted = 0, refused = 0;
  bool replay = false;
};

template <class Refusal, class Read, class Judge>
FuzzTally run_fuzz(JsonFuzzer& fuzz, std::uint64_t n, const std::string& file, Read read,
                   Judge judge) {
  FuzzTally t;
  const auto [first, last] = fuzz_cases(n);
  t.replay = last - first < n;
  for (std::uint64_t k = first; k < last; ++k) {
    const std::string text = fuzz.text(k);
    if (t.replay) std::cout << "case " << k << ":\n" << text.substr(0, 2000) << "\n";
    std::ofstream(file, std::ios::trunc | std::ios::binary) << text;
    try {
      read(file);
      ++t.accepted;
    } catch (const Refusal& e) {
      const std::string why = e.what();
      if (t.replay) std::cout << "refused: " << why << "\n";
      ++t.refused;
      EXPECT_LT(why.size(), 2000u) << "case " << k << ": the message repeats the input";
      if (!judge(k, text, why)) return t;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << k << " threw " << typeid(e).name() << ": " << e.what() << "\n"
                    << text.substr(0, 400);
      return t;
    }
  }
  return t;
}

}  // namespace wetsim::testing

#include "driver/backoff.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>

namespace wetsweep {
namespace {

using nlohmann::json;

const char* key_of(BackoffFrom from) {
  return from == BackoffFrom::kSubmit ? "backoff.submit" : "backoff.queue";
}
constexpr const char* kHeldKey = "held.submit";

std::string clock_time(double unix_seconds) {
  return fmt::format("{:%Y-%m-%d %H:%M:%S}",
                     fmt::localtime(static_cast<std::time_t>(std::floor(unix_seconds))));
}

}  // namespace

std::optional<Backoff> read_backoff(const wetstore::Store& store, BackoffFrom from) {
  const auto text = store.setting(key_of(from));
  if (!text) return std::nullopt;
  // Written by note_refusal alone; a damaged one is as good as none (the next refusal
  // writes it again).
  const json j = json::parse(*text, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  Backoff b;
  b.reason = j.value("reason", "");
  b.since = j.value("since", 0.0);
  b.refusals = j.value("refusals", 0);
  b.next_try = j.value("next_try", 0.0);
  return b;
}

bool backing_off(const wetstore::Store& store, BackoffFrom from, double now) {
  const auto b = read_backoff(store, from);
  return b && now < b->next_try;
}

Backoff note_refusal(wetstore::Store& store, BackoffFrom from, const std::string& reason,
                     double now, double first_seconds, double max_seconds) {
  Backoff b = read_backoff(store, from).value_or(Backoff{"", now, 0, now});
  b.reason = reason;
  b.refusals += 1;
  const double delay =
      std::min(max_seconds, first_seconds * std::pow(2.0, std::min(b.refusals - 1, 30)));
  b.next_try = now + delay;
  store.set_setting(key_of(from), json{{"reason", b.reason},
                                       {"since", b.since},
                                       {"refusals", b.refusals},
                                       {"next_try", b.next_try}}
                                      .dump());
  return b;
}

void clear_backoff(wetstore::Store& store, BackoffFrom from) {
  if (store.setting(key_of(from))) store.erase_setting(key_of(from));
}

std::string read_held(const wetstore::Store& store) {
  return store.setting(kHeldKey).value_or("");
}

void note_held(wetstore::Store& store, const std::string& why) {
  if (why == read_held(store)) return;  // one write per change, not per pass
  if (why.empty()) {
    store.erase_setting(kHeldKey);
  } else {
    store.set_setting(kHeldKey, why);
  }
}

std::string describe_waits(const wetstore::Store& store, double now) {
  std::string out;
  for (const BackoffFrom from : {BackoffFrom::kQueue, BackoffFrom::kSubmit}) {
    const auto b = read_backoff(store, from);
    if (!b) continue;
    out += fmt::format(
        "{} {} time{} in a row since {}: {}; {}\n",
        from == BackoffFrom::kSubmit ? "Slurm refused submissions" : "the Slurm queue could not be read",
        b->refusals, b->refusals == 1 ? "" : "s", clock_time(b->since), b->reason,
        now < b->next_try ? fmt::format("the driver tries again at {}", clock_time(b->next_try))
                          : "the next pass of the driver tries again");
  }
  const std::string held = read_held(store);
  if (!held.empty()) out += "held back: " + held + "\n";
  return out;
}

}  // namespace wetsweep

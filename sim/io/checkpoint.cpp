#include "io/checkpoint.h"

#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "contract/checkpoint_header.h"
#include "contract/fnv_hash.h"
#include "contract/run_folder_files.h"
#include "io/byte_stream.h"
#include "io/file_util.h"

namespace wetsim {

using wetcontract::fnv1a;
namespace {

using wetcontract::kCheckpointFile;
using wetcontract::kCheckpointVersion;
using wetcontract::kNewCheckpointFile;
using wetcontract::kPreviousCheckpointFile;

void put_bins(ByteWriter& w, const BinSums& b) {
  w.put_vector(b.vy_sum);
  w.put_vector(b.small_count);
  w.put_vector(b.large_count);
  w.put(b.harmonic_sum);
  w.put(b.samples);
}

BinSums get_bins(ByteReader& r) {
  BinSums b;
  b.vy_sum = r.get_vector<double>();
  b.small_count = r.get_vector<double>();
  b.large_count = r.get_vector<double>();
  b.harmonic_sum = r.get<double>();
  b.samples = r.get<std::uint64_t>();
  return b;
}

// The State, field by field. Reading mirrors writing line by line.
void put_state(ByteWriter& w, const State& s) {
  w.put_vector(s.id);
  w.put_vector(s.species);
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.field_fy}) w.put_vector(*v);
  w.put_vector(s.image_x);
  w.put_vector(s.image_y);
  for (const auto& g : s.gear_x) w.put_vector(g);
  for (const auto& g : s.gear_y) w.put_vector(g);
  w.put_vector(s.ref_x);
  w.put_vector(s.ref_y);
  std::vector<std::int32_t> bridges;
  for (const IdPair& p : s.pairs.bridge_table(s.id)) {
    bridges.push_back(p.lo);
    bridges.push_back(p.hi);
  }
  w.put_vector(bridges);
  w.put(s.dt);
  w.put(static_cast<std::uint8_t>(s.phase));
  for (std::uint64_t v : {s.step, s.phase_step, s.forcing_start}) w.put(v);
  w.put(s.forcing_index);
  w.put(s.forcing_step);
  w.put(s.forcing_steps_done);
  w.put(s.rng.words());
  put_bins(w, s.interval);
  put_bins(w, s.half);
  for (std::uint64_t v : {s.ruptures, s.ruptures_interval, s.ruptures_half}) w.put(v);
  w.put(s.injected);
  w.put(s.drag_work);
  w.put(s.bridge_loss);
  w.put(s.energy_reference);
  w.put_vector(s.quiet.ruptures);
  w.put_vector(s.quiet.dvy);
  for (std::uint64_t v : {s.quiet.filled, s.quiet.open_ruptures, s.quiet.window_ruptures}) w.put(v);
  w.put_vector(s.finished_steps);
  w.put(s.max_overlap_seen);
  for (std::uint64_t v : {s.written.series, s.written.steps, s.written.snapshots}) w.put(v);
  w.put(s.wall_seconds);
}

// Format 2 (before 64-bit images and the sliding early-stop window), read for `inspect` and
// for a state's last look: its specs used forcing.arrest_rupture_rate, which wetsim now
// refuses, so such a run cannot be resumed, only read.
struct StepSummaryV2 {
  std::int32_t stage = 0, kind = 0;
  double F_e = 0, t_start = 0, t_end = 0, dvy = 0, dvy_harmonic = 0, rupture_rate = 0;
  std::int32_t arrested = 0;
};

std::vector<std::int64_t> get_images(ByteReader& r, std::uint32_t version) {
  if (version >= 3) return r.get_vector<std::int64_t>();
  const auto old = r.get_vector<std::int32_t>();
  return {old.begin(), old.end()};
}

State get_state(ByteReader& r, std::vector<IdPair>& bridges, std::uint32_t version) {
  State s;
  s.id = r.get_vector<std::int32_t>();
  s.species = r.get_vector<std::uint8_t>();
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.field_fy}) {
    *v = r.get_vector<double>();
  }
  s.image_x = get_images(r, version);
  s.image_y = get_images(r, version);
  for (auto& g : s.gear_x) g = r.get_vector<double>();
  for (auto& g : s.gear_y) g = r.get_vector<double>();
  s.ref_x = r.get_vector<double>();
  s.ref_y = r.get_vector<double>();
  const auto b = r.get_vector<std::int32_t>();
  for (std::size_t k = 0; k + 1 < b.size(); k += 2) bridges.push_back({b[k], b[k + 1]});
  s.dt = r.get<double>();
  s.phase = static_cast<Phase>(r.get<std::uint8_t>());
  s.step = r.get<std::uint64_t>();
  s.phase_step = r.get<std::uint64_t>();
  s.forcing_start = r.get<std::uint64_t>();
  s.forcing_index = r.get<std::uint32_t>();
  s.forcing_step = r.get<std::uint64_t>();
  s.forcing_steps_done = r.get<std::uint64_t>();
  s.rng.set_words(r.get<std::array<std::uint64_t, 4>>());
  s.interval = get_bins(r);
  s.half = get_bins(r);
  s.ruptures = r.get<std::uint64_t>();
  s.ruptures_interval = r.get<std::uint64_t>();
  s.ruptures_half = r.get<std::uint64_t>();
  s.injected = r.get<double>();
  s.drag_work = r.get<double>();
  s.bridge_loss = r.get<double>();
  s.energy_reference = r.get<double>();
  if (version >= 3) {
    s.quiet.ruptures = r.get_vector<std::uint64_t>();
    s.quiet.dvy = r.get_vector<double>();
    s.quiet.filled = r.get<std::uint64_t>();
    s.quiet.open_ruptures = r.get<std::uint64_t>();
    s.quiet.window_ruptures = r.get<std::uint64_t>();
    if (s.quiet.ruptures.size() != s.quiet.dvy.size())
      throw std::runtime_error("early-stop window rings of different lengths");
    s.finished_steps = r.get_vector<StepSummary>();
  } else {
    r.get<std::uint64_t>();  // quiet_since, quiet_dvy_sum, quiet_samples of the old rule
    r.get<double>();
    r.get<std::uint64_t>();
    for (const StepSummaryV2& o : r.get_vector<StepSummaryV2>()) {
      StepSummary n;
      n.stage = o.stage;
      n.kind = o.kind;
      n.F_e = o.F_e;
      n.t_start = o.t_start;
      n.t_end = o.t_end;
      n.dvy = o.dvy;
      n.dvy_harmonic = o.dvy_harmonic;
      n.rupture_rate = o.rupture_rate;  // whole system then
      n.arrested = o.arrested;
      s.finished_steps.push_back(n);
    }
  }
  s.max_overlap_seen = r.get<double>();
  s.written.series = r.get<std::uint64_t>();
  s.written.steps = r.get<std::uint64_t>();
  s.written.snapshots = r.get<std::uint64_t>();
  s.wall_seconds = r.get<double>();
  const std::size_t n = s.id.size();
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.field_fy, &s.ref_x}) {
    if (v->size() != n) throw std::runtime_error("per-disk arrays of different lengths");
  }
  if (static_cast<std::uint8_t>(s.phase) > static_cast<std::uint8_t>(Phase::kDone)) {
    throw std::runtime_error("unknown phase");
  }
  return s;
}

std::vector<unsigned char> checkpoint_bytes(const State& s, std::uint64_t spec_hash) {
  if (!s.pending.empty()) {
    throw CheckpointError("internal: checkpoint requested with output rows not yet written");
  }
  ByteWriter payload;
  put_state(payload, s);
  wetcontract::CheckpointHeader header;
  header.spec_hash = spec_hash;
  header.step = s.step;
  header.payload_size = payload.bytes().size();
  ByteWriter file;
  file.put(wetcontract::encode_checkpoint_header(header));
  auto& bytes = file.bytes();
  bytes.insert(bytes.end(), payload.bytes().begin(), payload.bytes().end());
  file.put(fnv1a(bytes.data(), bytes.size()));
  return std::move(bytes);
}

}  // namespace

void write_state_file(const std::string& dir, const char* name, const State& s,
                      std::uint64_t spec_hash) {
  const std::vector<unsigned char> bytes = checkpoint_bytes(s, spec_hash);
  const std::filesystem::path d(dir);
  try {
    write_file_atomically((d / name).string(), bytes.data(), bytes.size());
  } catch (const IoError& e) {
    throw CheckpointError(e.what());
  }
}

void write_checkpoint(const std::string& dir, const State& s, std::uint64_t spec_hash) {
  const std::vector<unsigned char> bytes = checkpoint_bytes(s, spec_hash);
  namespace fs = std::filesystem;
  const fs::path d(dir);
  try {
    write_file_atomically((d / kNewCheckpointFile).string(), bytes.data(), bytes.size());
    std::error_code ec;
    if (fs::exists(d / kCheckpointFile)) {
      fs::rename(d / kCheckpointFile, d / kPreviousCheckpointFile, ec);
      if (ec) throw IoError((d / kCheckpointFile).string() + ": rename failed: " + ec.message());
    }
    fs::rename(d / kNewCheckpointFile, d / kCheckpointFile, ec);
    if (ec) throw IoError((d / kCheckpointFile).string() + ": rename failed: " + ec.message());
    fsync_path(dir);
  } catch (const IoError& e) {
    throw CheckpointError(e.what());
  }
}

LoadedCheckpoint read_checkpoint(const std::string& path, std::uint64_t expected_hash) {
  std::vector<unsigned char> bytes;
  try {
    bytes = read_file(path);
  } catch (const IoError& e) {
    throw CheckpointError(e.what());
  }
  auto refuse = [&](const std::string& why) {
    return CheckpointError(fmt::format("{}: refused: {}", path, why));
  };
  constexpr std::size_t kHeader = wetcontract::kCheckpointHeaderBytes;
  if (bytes.size() >= 8 && !wetcontract::has_checkpoint_magic(bytes.data(), bytes.size())) {
    throw refuse("not a wetsim checkpoint (bad magic)");
  }
  if (bytes.size() < kHeader + 8) throw refuse("truncated (shorter than the header)");
  const wetcontract::CheckpointHeader head =
      *wetcontract::decode_checkpoint_header(bytes.data(), bytes.size());
  const auto version = head.version;
  const auto hash = head.spec_hash;
  const auto step = head.step;
  const auto size = head.payload_size;
  if (head.byte_order != wetcontract::kByteOrderMark) {
    throw refuse("written on a machine of another byte order");
  }
  if (version < wetcontract::kOldestCheckpointVersion || version > kCheckpointVersion) {
    throw refuse(fmt::format("format version {} (this wetsim reads {} to {})", version,
                             wetcontract::kOldestCheckpointVersion, kCheckpointVersion));
  }
  if (size != bytes.size() - kHeader - 8) {
    throw refuse(fmt::format("truncated or padded: payload should be {} bytes, file holds {}", size,
                             bytes.size() - kHeader - 8));
  }
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (stored != fnv1a(bytes.data(), bytes.size() - 8)) {
    throw refuse("checksum mismatch (the file is corrupt)");
  }
  if (expected_hash != 0 && hash != expected_hash) {
    throw refuse(fmt::format("written by another run (spec hash {:016x}, this run is {:016x})",
                             hash, expected_hash));
  }
  LoadedCheckpoint out;
  out.file = path;
  out.spec_hash = hash;
  try {
    ByteReader r(bytes.data() + kHeader, size);
    out.state = get_state(r, out.bridges, version);
    out.version = version;
    if (!r.at_end()) throw std::runtime_error("trailing bytes after the state");
  } catch (const std::runtime_error& e) {
    throw refuse(std::string("malformed state: ") + e.what());
  }
  if (out.state.step != step) throw refuse("header step disagrees with the state");
  return out;
}

LoadedCheckpoint load_latest_checkpoint(const std::string& dir, std::uint64_t expected_hash,
                                        std::vector<std::string>& refused) {
  namespace fs = std::filesystem;
  LoadedCheckpoint best;
  bool found = false;
  for (const char* name : wetcontract::kCheckpointFiles) {
    const fs::path p = fs::path(dir) / name;
    if (!fs::exists(p)) continue;
    try {
      LoadedCheckpoint c = read_checkpoint(p.string(), expected_hash);
      if (!found || c.state.step > best.state.step) {
        best = std::move(c);
        found = true;
      }
    } catch (const CheckpointError& e) {
      refused.push_back(e.what());
    }
  }
  if (!found) {
    std::string msg = dir + ": no valid checkpoint";
    for (const auto& r : refused) msg += "\n  " + r;
    throw CheckpointError(msg);
  }
  return best;
}

}  // namespace wetsim

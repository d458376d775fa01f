// Every variant a spec can name, each in one list: the integrators, the pair loops and the
// repulsion exponents. The spec's reader and schema (spec_json.cpp), the checks across fields,
// the dispatch (integrate/integrator.cpp) and wetsim's options read these lists, so adding a
// variant is one entry here and its code; the dispatch switches on the enum, so the compiler
// names a variant it does not handle.
#pragma once

#include <array>
#include <string_view>

namespace wetsim {

enum class IntegratorKind { kVerlet, kGear5 };

struct IntegratorVariant {
  IntegratorKind kind;
  std::string_view name;                   // numerics.integrator
  std::string_view default_bridge_events;  // numerics.bridge_events when the spec names none
  bool exact_bridge_events;                // can place bridge events inside the step
  std::string_view doc;
};

inline constexpr std::array<IntegratorVariant, 2> kIntegratorVariants{{
    {IntegratorKind::kVerlet, "verlet", "exact", true, "velocity Verlet (kick-drift-kick)"},
    {IntegratorKind::kGear5, "gear5", "step", false, "Gear's fifth-order predictor-corrector"},
}};

// nullptr for a name that is none of them.
constexpr const IntegratorVariant* find_integrator(std::string_view name) {
  for (const IntegratorVariant& v : kIntegratorVariants) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

template <class Variants>
constexpr auto names_of(const Variants& variants) {
  std::array<std::string_view, std::tuple_size_v<Variants>> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = variants[i].name;
  return names;
}

inline constexpr auto kIntegratorNames = names_of(kIntegratorVariants);

struct PairKernelVariant {
  std::string_view name;  // numerics.pair_kernel
  std::string_view doc;
};

inline constexpr std::array<PairKernelVariant, 2> kPairKernelVariants{{
    {"half", "each pair once, its force scattered onto both disks (forces/pair_forces.h)"},
    {"full", "each pair in both rows, rows summed in SIMD lanes (forces/full_pair_kernel.h)"},
}};
inline constexpr auto kPairKernelNames = names_of(kPairKernelVariants);

inline constexpr std::array<std::string_view, 2> kBridgeEventTimings{"exact", "step"};

// The repulsion exponents a of Eq. (2a) the force law is compiled for (model/repulsion_law.h).
inline constexpr std::array<double, 2> kRepulsionExponents{0.5, 1.5};

}  // namespace wetsim

// The constants a run derives from its model, computed once and handed to everything that
// needs them (the pattern of HOOMD's param_type): the engine, the force field, the spec's
// validation and the default time step all read the same s_c and the same list cutoff, so
// they cannot disagree about what eps means. F_c = 1 is the unit of force, but s_c = eps / F_c
// is still derived here, in one place, so a model with another F_c changes one line.
#pragma once

#include "model/capillary_bridge.h"
#include "model/disk_species.h"
#include "spec/run_spec.h"

namespace wetsim {

struct ModelConstants {
  ModelConstants(const ModelParams& model, double skin)
      : rupture_distance(model.epsilon / kCapillaryForce),
        species(model.radius_ratio, model.C, rupture_distance, skin),
        bridge{rupture_distance},
        list_cutoff(species.pair(kLarge, kLarge).reach + skin) {}

  double rupture_distance;  // s_c = eps / F_c
  DiskSpecies species;      // radii, masses, pair constants (Eq. 2b), reach and list radii
  CapillaryBridge bridge;   // Eq. (1) with this s_c
  double list_cutoff;       // 2 R_l + s_c + skin: the farthest pair the Verlet list holds
};

}  // namespace wetsim

// The physical state point of a run: packing fraction phi, bridge energy epsilon and box
// size L, as the canonical spec's model section holds them. The runs, state_points and
// bisection_chains tables each keep these three columns so that reports can sort and fit by
// them without parsing a spec; a study's own label of a point (its axis values, point_json)
// is another thing and stays text.
#pragma once

namespace wetstore {

struct StatePoint {
  double phi = 0, epsilon = 0, L = 0;
  friend bool operator==(const StatePoint&, const StatePoint&) = default;
};

}  // namespace wetstore

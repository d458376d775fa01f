// How a study's reader words what it refuses, shared by the reader (study.cpp), the sections'
// descriptions (study_fields.h), the Slurm block (study_slurm.cpp) and the expansion.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace wetsweep {

// "unknown key; did you mean X? (allowed: a, b, c)": a misspelt key is named with the one meant.
std::string unknown_key(const std::string& key, const std::vector<std::string>& allowed);
// A value as an error message quotes it: JSON, cut to 60 characters.
std::string show_value(const nlohmann::json& v);

}  // namespace wetsweep

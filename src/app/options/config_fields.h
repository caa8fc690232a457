// SlamConfig's parameters read from and written to JSON, by the names of
// core/slam_config.h: a config-file key or a `--set key=value` sets the member
// it names, so a parameter goes from the command line to its module without
// being copied on the way.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/slam_config.h"

namespace rbpf {

// Applies a JSON object {"particles": 60, "sigma": 0.05, ...}. Throws
// std::runtime_error("SOURCE: ...") for an unknown key or a value of the wrong type.
void apply_config_json(const nlohmann::json& j, SlamConfig& config, const std::string& source);

// Reads and parses a JSON file (`what`: "config file", "board profile").
// Throws std::runtime_error naming PATH: "PATH: is a directory",
// "PATH: cannot open WHAT: reason", "PATH: cannot read WHAT: reason",
// "PATH: not valid JSON: ...".
nlohmann::json read_json_file(const std::string& path, const std::string& what, bool allow_comments);

// Reads a JSON config file (comments allowed) and applies it.
void apply_config_file(const std::string& path, SlamConfig& config);

// Applies "key=value". Throws std::runtime_error naming the key on bad input.
void apply_config_assignment(const std::string& assignment, SlamConfig& config);

// Every parameter with its current value.
nlohmann::json config_to_json(const SlamConfig& config);

// "name = default    # description; range" lines, one per parameter.
std::string describe_config_fields();

// The parameter list of docs/design/parameters.md: a Markdown table of every
// parameter's name, default, range, gmapping preset value and description.
std::string config_fields_markdown();

}  // namespace rbpf

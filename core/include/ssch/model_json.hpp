// The JSON model, version 1 (DESIGN.md). Reading validates everything; every error is one line:
//   "FILE: /json/pointer: expected ..., got ..."
#pragma once

#include <filesystem>
#include <string>

#include "ssch/model.hpp"

namespace ssch {

inline constexpr int kModelVersion = 1;

/// Parses and validates a model; `source` names it in errors (normally the file name).
Model parseModel(const std::string& text, const std::string& source);

/// Reads and validates a model file. Throws InputError.
Model readModel(const std::filesystem::path& file);

/// Serialises the model; doubles are written with round-trip precision, so reading the text back
/// gives an identical model.
std::string modelToJson(const Model& model);

/// Writes the model atomically.
void writeModel(const Model& model, const std::filesystem::path& file);

}  // namespace ssch

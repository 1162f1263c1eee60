#include "ssch/trajectory.hpp"

#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "ssch/input_file.hpp"
#include "ssch/number_text.hpp"
#include "ssch/utf8.hpp"

namespace ssch {
namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

/// Lines that end in CR alone (classic Mac OS) read as one line with CRs inside: its header
/// named a column 'j2\r0' that is not a joint.
void refuseBareCarriageReturn(const std::string& line, const std::string& where) {
  const std::size_t cr = line.find('\r');
  if (cr != std::string::npos && cr + 1 != line.size()) {
    throw InputError(where +
                     ": a carriage return inside the line (lines must end in LF or CRLF, not CR "
                     "alone)");
  }
}

double parseNumber(const std::string& cell, const std::string& where) {
  const std::optional<double> value = parseDouble(cell);
  if (!value) throw InputError(where + ": expected a number, got '" + excerpt(cell) + "'");
  if (!std::isfinite(*value))
    throw InputError(where + ": expected a finite number, got '" + excerpt(cell) + "'");
  return *value;
}

}  // namespace

Trajectory parseTrajectory(const std::string& text, const std::string& source,
                           const Kinematics& kinematics) {
  // A UTF-8 byte order mark, which spreadsheets write, is no part of the header.
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  std::stringstream in(text.rfind(kByteOrderMark, 0) == 0 ? text.substr(kByteOrderMark.size())
                                                          : text);
  std::string line;
  int line_number = 0;
  auto at = [&](int line_no) { return source + ":" + std::to_string(line_no); };

  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++line_number;
    refuseBareCarriageReturn(line, at(line_number));
    if (line.find_first_not_of(" \t\r") != std::string::npos) header = splitCsvLine(line);
  }
  if (header.empty())
    throw InputError(source + ": the file is empty (expected a header t,<joints...>)");
  if (header[0] != "t") {
    throw InputError(at(line_number) + ": the first column must be 't', got '" +
                     excerpt(header[0]) + "'");
  }
  const int joints = kinematics.jointCount();
  std::vector<int> position_column(joints, -1);
  std::vector<int> velocity_column(joints, -1);
  for (std::size_t c = 1; c < header.size(); ++c) {
    std::string name = header[c];
    const bool is_velocity = name.size() > 4 && name.compare(name.size() - 4, 4, ".vel") == 0;
    if (is_velocity) name.resize(name.size() - 4);
    const int j = kinematics.jointIndex(name);
    if (j < 0) {
      throw InputError(at(line_number) + ": column " + std::to_string(c + 1) + " '" +
                       excerpt(header[c]) + "' is not an independent joint of the model");
    }
    int& column = is_velocity ? velocity_column[j] : position_column[j];
    if (column >= 0) {
      throw InputError(at(line_number) + ": duplicate column '" + excerpt(header[c]) + "'");
    }
    column = static_cast<int>(c);
  }
  for (int j = 0; j < joints; ++j) {
    if (position_column[j] < 0) {
      throw InputError(at(line_number) + ": no column for joint '" + kinematics.jointNames()[j] +
                       "'");
    }
  }

  Trajectory trajectory;
  bool all_velocities = true;
  for (int j = 0; j < joints; ++j) all_velocities = all_velocities && velocity_column[j] >= 0;
  trajectory.velocities_given = all_velocities;
  while (std::getline(in, line)) {
    ++line_number;
    refuseBareCarriageReturn(line, at(line_number));
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = splitCsvLine(line);
    if (cells.size() != header.size()) {
      throw InputError(at(line_number) + ": expected " + std::to_string(header.size()) +
                       " values, got " + std::to_string(cells.size()));
    }
    const double t = parseNumber(cells[0], at(line_number) + ": column t");
    if (!trajectory.time.empty() && !(t > trajectory.time.back())) {
      throw InputError(at(line_number) + ": time " + excerpt(cells[0]) +
                       " does not increase (times must be strictly increasing)");
    }
    std::vector<double> q(joints);
    std::vector<double> qd(joints, 0.0);
    for (int j = 0; j < joints; ++j) {
      q[j] = parseNumber(cells[position_column[j]], at(line_number) + ": column '" +
                                                        excerpt(header[position_column[j]]) + "'");
      if (velocity_column[j] >= 0) {
        qd[j] =
            parseNumber(cells[velocity_column[j]],
                        at(line_number) + ": column '" + excerpt(header[velocity_column[j]]) + "'");
      }
    }
    trajectory.time.push_back(t);
    trajectory.position.push_back(std::move(q));
    trajectory.velocity.push_back(std::move(qd));
  }
  if (trajectory.time.empty()) throw InputError(source + ": no samples after the header");

  // Finite differences for the joints without a velocity column.
  const std::size_t n = trajectory.time.size();
  for (int j = 0; j < joints; ++j) {
    if (velocity_column[j] >= 0 || n < 2) continue;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1;
      const std::size_t b = k + 1 == n ? k : k + 1;
      trajectory.velocity[k][j] = (trajectory.position[b][j] - trajectory.position[a][j]) /
                                  (trajectory.time[b] - trajectory.time[a]);
    }
  }
  return trajectory;
}

Trajectory readTrajectory(const std::filesystem::path& file, const Kinematics& kinematics) {
  // An hour of 1 kHz samples of 20 joints with velocities is about 1.5 GB of CSV.
  constexpr std::uint64_t kMaxTrajectoryBytes = std::uint64_t{4} << 30;
  return parseTrajectory(readInputFile(file, kMaxTrajectoryBytes), file.string(), kinematics);
}

}  // namespace ssch

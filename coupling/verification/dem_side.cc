// SPDX-License-Identifier: MIT
#include "coupling/verification/dem_side.h"

#include "coupling/base/input_file.h"
#include "coupling/io/parameter_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

namespace ratchet {

namespace {
// Frequencies read back from a CSV's 8 significant digits against those of a table.
bool same_frequency(double a, double b) {
  return std::abs(a - b) <= 1e-7 * std::max(std::abs(a), std::abs(b));
}
} // namespace

const DemFrequency* DemSide::find(double rpm) const {
  for (const DemFrequency& f : frequencies)
    if (same_frequency(f.rpm, rpm)) return &f;
  return nullptr;
}

namespace {

// A CSV file with a header line, its cells looked up by column name.
class CsvFile {
public:
  explicit CsvFile(const std::string& path) : path_(path) {
    std::ifstream in;
    try {
      in = open_input_file(path, path);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + " is empty");
    const auto header = split_csv(line);
    for (std::size_t k = 0; k < header.size(); ++k) column_[header[k]] = k;
    for (int number = 2; std::getline(in, line); ++number) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      rows_.push_back(split_csv(line));
      lines_.push_back(number);
      if (rows_.back().size() != header.size())
        throw std::runtime_error(path + ", line " + std::to_string(number) + ": " +
                                 std::to_string(rows_.back().size()) + " cells, the header has " +
                                 std::to_string(header.size()));
    }
  }
  std::size_t rows() const { return rows_.size(); }
  const std::string& text(std::size_t row, const std::string& name) const {
    const auto it = column_.find(name);
    if (it == column_.end()) throw std::runtime_error(path_ + " has no column " + name);
    return rows_[row][it->second];
  }
  /// A whole number >= 1 (a count, a seed).
  int count(std::size_t row, const std::string& name) const {
    const double v = number(row, name);
    if (!(v >= 1 && v <= 1e9 && v == std::floor(v)))
      throw std::runtime_error(path_ + ", line " + std::to_string(lines_[row]) + ", column " +
                               name + ": '" + text(row, name) + "' is not a whole number >= 1");
    return static_cast<int>(v);
  }
  /// A number; "nan" (what the writer gives for what is not finite) is NaN.
  double number(std::size_t row, const std::string& name) const {
    const std::string& t = text(row, name);
    if (t == "nan") return NAN;
    double v = 0;
    if (!io::parse_double(t, v))
      throw std::runtime_error(path_ + ", line " + std::to_string(lines_[row]) + ", column " +
                               name + ": '" + t + "' is not a number");
    return v;
  }

private:
  std::string path_;
  std::map<std::string, std::size_t> column_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
};

} // namespace

DemSide read_dem_side(const std::string& folder) {
  namespace fs = std::filesystem;
  auto file = [&](const char* name) { return (fs::path(folder) / name).string(); };
  DemSide side;
  const CsvFile table(file("verification.csv"));
  if (table.rows() == 0) throw std::runtime_error(file("verification.csv") + " has no rows");
  for (std::size_t r = 0; r < table.rows(); ++r) {
    DemFrequency f;
    f.rpm = table.number(r, "frequency");
    if (side.find(f.rpm))
      throw std::runtime_error(file("verification.csv") + " has " + format_number(f.rpm) +
                               " rpm twice");
    const int seeds = table.count(r, "seeds");
    // Each quantity's mean in the column `name`, its error in `name`_error.
    auto stats = [&](const std::string& name) {
      return SeedStatistics{table.number(r, name), NAN, table.number(r, name + "_error"), seeds};
    };
    f.sigma = {table.number(r, "dem_sigma_mean"), table.number(r, "dem_sigma_sd"),
               table.number(r, "dem_sigma_error"), seeds};
    f.small_centroid = stats("dem_small_centroid");
    f.big_centroid = stats("dem_big_centroid");
    f.pressure_gradient = stats("dem_pressure_gradient");
    f.kappa = stats("dem_kappa");
    f.between = stats("dem_between_sections");
    f.within = stats("dem_within_sections");
    side.frequencies.push_back(f);
  }
  auto entry = [&](const CsvFile& csv, std::size_t row, const char* name) -> DemFrequency& {
    const double rpm = csv.number(row, "frequency");
    for (DemFrequency& f : side.frequencies)
      if (same_frequency(f.rpm, rpm)) return f;
    throw std::runtime_error(file(name) + " has " + format_number(rpm) +
                             " rpm, verification.csv does not");
  };
  const CsvFile history(file("history.csv"));
  for (std::size_t r = 0; r < history.rows(); ++r) {
    DemFrequency& f = entry(history, r, "history.csv");
    if (history.number(r, "cycle") != static_cast<double>(f.history_mean.size() + 1))
      throw std::runtime_error(file("history.csv") + ": the cycles of " + format_number(f.rpm) +
                               " rpm are not 1, 2, ... in order");
    f.history_mean.push_back(history.number(r, "dem_sigma_mean"));
    f.history_error.push_back(history.number(r, "dem_sigma_error"));
  }
  const CsvFile profiles(file("profiles.csv"));
  for (std::size_t r = 0; r < profiles.rows(); ++r) {
    DemFrequency& f = entry(profiles, r, "profiles.csv");
    f.y.push_back(profiles.number(r, "y"));
    f.width.push_back(profiles.number(r, "width"));
    f.h_big.push_back(profiles.number(r, "dem_h_big"));
    f.h_big_error.push_back(profiles.number(r, "dem_h_big_error"));
    f.h_small.push_back(profiles.number(r, "dem_h_small"));
    f.h_small_error.push_back(profiles.number(r, "dem_h_small_error"));
    f.local_h_big.push_back(profiles.number(r, "dem_local_h_big"));
    f.local_h_small.push_back(profiles.number(r, "dem_local_h_small"));
  }
  const CsvFile runs(file("verification_runs.csv"));
  for (std::size_t r = 0; r < runs.rows(); ++r) {
    DemRunRecord run;
    run.rpm = entry(runs, r, "verification_runs.csv").rpm;
    run.seed = runs.count(r, "seed");
    run.sigma = runs.number(r, "sigma_s");
    run.source = "reference";
    run.seconds = runs.number(r, "seconds");
    run.cycles_run = 0;
    run.key = runs.text(r, "key");
    run.pressure_gradient = runs.number(r, "pressure_gradient");
    run.kappa = runs.number(r, "kappa");
    for (const DemRunRecord& other : side.runs)
      if (other.rpm == run.rpm && other.seed == run.seed)
        throw std::runtime_error(file("verification_runs.csv") + " has the run at " +
                                 format_number(run.rpm) + " rpm, seed " + std::to_string(run.seed) +
                                 " twice");
    side.runs.push_back(run);
  }
  return side;
}

DemSide shortened(const DemSide& side, double reference_cycles, int cycles) {
  if (cycles < 1 || cycles > reference_cycles)
    throw std::invalid_argument("shortened: cycles outside [1, the reference's]");
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  const SeedStatistics none{unknown, unknown, unknown, 0};
  DemSide out;
  for (DemFrequency f : side.frequencies) {
    if (f.history_mean.size() < static_cast<std::size_t>(cycles))
      throw std::invalid_argument("shortened: a history shorter than the cycles kept");
    const int seeds = f.sigma.seeds;
    const double error = f.history_error[cycles - 1];
    f.sigma = {f.history_mean[cycles - 1], error * std::sqrt(static_cast<double>(seeds)), error,
               seeds};
    f.small_centroid = f.big_centroid = f.pressure_gradient = f.kappa = none;
    f.between = f.within = none;
    f.history_mean.resize(cycles);
    f.history_error.resize(cycles);
    f.y.clear(), f.h_big.clear(), f.h_big_error.clear(), f.h_small.clear();
    f.h_small_error.clear(), f.local_h_big.clear(), f.local_h_small.clear(), f.width.clear();
    out.frequencies.push_back(std::move(f));
  }
  for (DemRunRecord r : side.runs) {
    r.sigma = r.pressure_gradient = r.kappa = unknown;
    r.seconds *= cycles / reference_cycles;
    out.runs.push_back(std::move(r));
  }
  return out;
}

} // namespace ratchet

// SPDX-License-Identifier: MIT
#include "coupling/jobs/continuum_report.h"

#include "coupling/base/parameter_error.h"
#include "coupling/base/wall_clock.h"
#include "coupling/jobs/job.h"

#include <cmath>
#include <cstdio>
#include <deal.II/base/data_out_base.h>
#include <deal.II/numerics/data_out.h>
#include <sstream>

namespace ratchet {

using continuum::big_layer;
using continuum::small_layer;

/// Fields of one output time as VTU, listed in a PVD record for ParaView.
class ContinuumReporter::FieldWriter {
public:
  FieldWriter(ContinuumReporter& owner) : owner_(owner) {}
  void write(const continuum::TwoLayerModel& m, const continuum::Vector& h, double t) {
    dealii::Vector<double> hb(m.nodes()), hs(m.nodes()), surface(m.nodes()), pressure(m.nodes()),
        width(m.nodes());
    for (unsigned int i = 0; i < m.nodes(); ++i) {
      hb[i] = h[m.index(big_layer, i)], hs[i] = h[m.index(small_layer, i)];
      surface[i] = hb[i] + hs[i];
      pressure[i] = hb[i] * m.closures().pressure_ratio();
      width[i] = m.width_at_node(i);
    }
    dealii::DataOut<1> out;
    out.attach_dof_handler(m.dof_handler());
    out.add_data_vector(hb, "h_b");
    out.add_data_vector(hs, "h_s");
    out.add_data_vector(surface, "surface");
    out.add_data_vector(hs, "interface");
    out.add_data_vector(pressure, "P");
    out.add_data_vector(width, "width");
    out.build_patches();
    char name[64];
    std::snprintf(name, sizeof name, "fields_%05zu.vtu", records_.size());
    std::ostringstream vtu;
    out.write_vtu(vtu);
    owner_.out_.write(owner_.path(name), vtu.str());
    records_.emplace_back(t, std::string(name));
    std::ostringstream pvd;
    dealii::DataOutBase::write_pvd_record(pvd, records_);
    owner_.out_.write(owner_.path("fields.pvd"), pvd.str());
  }

private:
  ContinuumReporter& owner_;
  std::vector<std::pair<double, std::string>> records_;
};

ContinuumReporter::ContinuumReporter(OutputFolder& out, std::string subfolder,
                                     const ContinuumCase& c, bool quiet)
    : out_(out), sub_(std::move(subfolder)), case_(c), quiet_(quiet) {
  if (c.output.fields) fields_ = std::make_unique<FieldWriter>(*this);
  std::ostringstream s;
  const auto& psi = c.output.shift_percentages;
  s << "# time [sqrt(d_s/g)], sigma_s, ybar_s(psi) for psi [%] =";
  for (double p : psi) s << " " << p;
  s << ", P' [rho_s g], energy, min h [d_s]\ntime,sigma_s";
  for (double p : psi) s << ",ybar_s_" << p;
  s << ",pressure_gradient,energy,min_h\n";
  series_ = s.str();
  last_line_ = wall_now();
}

ContinuumReporter::~ContinuumReporter() = default;

std::string ContinuumReporter::path(const std::string& name) const {
  return sub_.empty() ? name : sub_ + "/" + name;
}

ContinuumObserver ContinuumReporter::observer(double rpm) {
  return [this, rpm](const continuum::TwoLayerModel& m, const continuum::Vector& h,
                     const ContinuumSample& s) {
    std::ostringstream row;
    row.precision(10);
    row << s.time << "," << s.diagnostics.segregation_index;
    for (double v : s.diagnostics.scaled_shift) row << "," << v;
    row << "," << s.diagnostics.pressure_gradient << "," << s.energy << "," << s.min_thickness
        << "\n";
    series_ += row.str();
    if (fields_) fields_->write(m, h, s.time);
    if (!quiet_ && wall_now() - last_line_ > 2.0) {
      last_line_ = wall_now();
      std::printf("  [%g rpm] t = %.4g of at most %.4g, sigma_s = %.4f\n", rpm, s.time,
                  case_.time.end_time, s.diagnostics.segregation_index);
      std::fflush(stdout);
    }
  };
}

void ContinuumReporter::write_series() {
  out_.write(path("time_series.csv"), series_);
}

io::Json continuum_summary(const ContinuumResult& r, const ContinuumCase& c) {
  std::string broken;
  for (const std::string& b : r.broken) broken += (broken.empty() ? "" : "; ") + b;
  io::Json shift = io::Json::object();
  const auto& psi = c.output.shift_percentages;
  for (std::size_t k = 0; k < psi.size(); ++k)
    shift[format_number(psi[k])] = r.final.scaled_shift[k];
  auto finite_or_nan = [](double v) { return std::isfinite(v) ? v : NAN; };
  io::Json j;
  j["status"] = status_name(r.broken.empty() ? Status::completed : Status::invariant_broken);
  j["frequency_rpm"] = r.frequency_rpm;
  j["cells"] = r.cells;
  j["geometry"] = c.model.geometry;
  j["time"] = r.report.time;
  j["steady"] = r.report.steady;
  j["time_to_steady"] = r.report.steady ? r.report.time : NAN;
  j["relaxation_time"] = {{"big", finite_or_nan(r.relaxation[big_layer])},
                          {"small", finite_or_nan(r.relaxation[small_layer])},
                          {"frozen_big", r.frozen(big_layer)},
                          {"frozen_small", r.frozen(small_layer)}};
  j["segregation_index"] = r.final.segregation_index;
  j["scaled_shift"] = shift;
  j["pressure_gradient"] = r.final.pressure_gradient;
  j["scaled_pressure_gradient"] = r.final.scaled_gradient;
  j["kappa"] = r.final.kappa;
  j["steps"] = r.report.steps;
  j["failed_steps"] = r.report.failed_steps;
  j["newton_iterations"] = r.report.newton_iterations;
  j["newton_failures"] = r.report.newton_failures;
  j["jacobian_setups"] = r.report.jacobian_setups;
  j["wall_seconds"] = r.seconds;
  j["invariants"] = {{"max_volume_error_big", r.report.max_volume_error[big_layer]},
                     {"max_volume_error_small", r.report.max_volume_error[small_layer]},
                     {"min_thickness", r.report.min_thickness},
                     {"max_energy_rise", r.report.max_energy_rise},
                     {"final_energy", r.final_energy},
                     {"energy_checked", r.energy_checked},
                     {"relative_tolerance", c.time.relative_tolerance},
                     {"positivity_rejections", r.report.positivity_rejections},
                     {"positivity_projections", r.report.projections},
                     {"max_projected_fraction", r.report.max_projected_fraction},
                     {"all_hold", r.broken.empty()},
                     {"broken", r.broken}};
  return j;
}

void ContinuumReporter::write_results(const ContinuumResult& r) {
  write_series();
  std::ostringstream prof;
  prof.precision(10);
  prof << "# final state at t = " << r.report.time
       << "; lengths in d_s, P in rho_s g d_s\ny,width,h_b,h_s,surface,interface,P\n";
  const LayerProfile& p = r.profile;
  for (std::size_t i = 0; i < p.y.size(); ++i)
    prof << p.y[i] << "," << p.width[i] << "," << p.h_big[i] << "," << p.h_small[i] << ","
         << p.h_big[i] + p.h_small[i] << "," << p.h_small[i] << "," << p.pressure[i] << "\n";
  out_.write(path("profile.csv"), prof.str());
  out_.write(path("summary.json"), continuum_summary(r, case_).dump(2) + "\n");
}

std::size_t best_frequency(const std::vector<ContinuumResult>& results) {
  std::size_t best = 0;
  for (std::size_t k = 0; k < results.size(); ++k)
    if (results[k].final.segregation_index > results[best].final.segregation_index) best = k;
  return best;
}

void write_sweep(OutputFolder& out, const std::vector<ContinuumResult>& results, double seconds) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "frequency_rpm,sigma_s,pressure_gradient,scaled_pressure_gradient,kappa,steady,"
         "time_to_steady,steps,wall_seconds\n";
  for (const auto& r : results)
    csv << r.frequency_rpm << "," << r.final.segregation_index << "," << r.final.pressure_gradient
        << "," << r.final.scaled_gradient << "," << r.final.kappa << "," << r.report.steady << ","
        << (r.report.steady ? r.report.time : -1) << "," << r.report.steps << "," << r.seconds
        << "\n";
  out.write("sweep.csv", csv.str());
  const std::size_t best = best_frequency(results);
  bool all_hold = true;
  for (const auto& r : results) all_hold = all_hold && r.broken.empty();
  io::Json j;
  j["status"] = status_name(all_hold ? Status::completed : Status::invariant_broken);
  j["best_frequency_rpm"] = results[best].frequency_rpm;
  j["best_segregation_index"] = results[best].final.segregation_index;
  j["frequencies"] = results.size();
  j["wall_seconds"] = seconds;
  out.write("summary.json", j.dump(2) + "\n");
  std::printf("best N = %g rpm (sigma_s = %.4f)\n", results[best].frequency_rpm,
              results[best].final.segregation_index);
}

} // namespace ratchet

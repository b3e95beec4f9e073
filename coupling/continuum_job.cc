// SPDX-License-Identifier: MIT
#include "coupling/continuum_job.h"

#include "continuum/layer_diagnostics.h"
#include "coupling/base/atomic_file.h"
#include "coupling/base/units.h"
#include "coupling/io/continuum_case.h"
#include "coupling/io/json_writer.h"
#include "coupling/io/parameter_file.h"
#include "coupling/version.h"
#include "dem/checkpoint.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/numerics/data_out.h>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace ratchet {

namespace fs = std::filesystem;
using continuum::big_layer;
using continuum::small_layer;

namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Declared {
  io::ParameterFile file;
  io::ContinuumCase c;
  Declared() { c.declare(file); }
};

void parse(Declared& d, const JobOptions& opt) {
  if (!opt.case_file.empty()) d.file.parse_file(opt.case_file);
  for (const auto& o : opt.overrides) d.file.apply_override(o);
}

/// One layer's nodal values, in the DoF order of the model's mesh.
dealii::Vector<double> layer(const continuum::TwoLayerModel& m, const continuum::Vector& h,
                             continuum::Layer l) {
  dealii::Vector<double> v(m.nodes());
  for (unsigned int i = 0; i < m.nodes(); ++i) v[i] = h[m.index(l, i)];
  return v;
}

/// Fields of one output time as VTU, listed in a PVD record for ParaView.
class FieldWriter {
public:
  explicit FieldWriter(fs::path dir) : dir_(std::move(dir)) {}
  void write(const continuum::TwoLayerModel& m, const continuum::Vector& h, double t) {
    const auto hb = layer(m, h, big_layer), hs = layer(m, h, small_layer);
    dealii::Vector<double> surface(hb), pressure(hb), width(m.nodes());
    surface += hs;
    pressure *= m.closures().pressure_ratio();
    for (unsigned int i = 0; i < m.nodes(); ++i) width[i] = m.width_at_node(i);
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
    write_file_atomically((dir_ / name).string(), vtu.str());
    records_.emplace_back(t, std::string(name));
    std::ostringstream pvd;
    dealii::DataOutBase::write_pvd_record(pvd, records_);
    write_file_atomically((dir_ / "fields.pvd").string(), pvd.str());
  }

private:
  fs::path dir_;
  std::vector<std::pair<double, std::string>> records_;
};

struct FrequencyResult {
  double rpm = 0, seconds = 0;
  continuum::IntegrationReport report;
  continuum::LayerDiagnostics final;
  double steady_time = -1;         ///< < 0: not reached
  double relaxation[2] = {0, 0};   ///< TwoLayerModel::relaxation_time per layer (final state)
  std::vector<std::string> broken; ///< continuum::invariant_violations (empty: all hold)
};

/// A layer that would need far longer than the run to relax (a relaxation time over 100 times
/// the time reached) is effectively frozen: the steady stop, which looks at the change per
/// output interval, cannot see it move. Named in the console and in summary.json.
bool frozen(const FrequencyResult& r, continuum::Layer l) {
  return r.relaxation[l] > 100 * std::max(r.report.time, 1e-300);
}

/// The model at one frequency, from the initial layers to steady state (or the end time).
FrequencyResult run_frequency(const io::ContinuumCase& c, double rpm, const fs::path& dir,
                              bool quiet) {
  const double t0 = wall_now();
  const continuum::ClosureValues closures = c.closures.at_frequency(rpm);
  const continuum::ChannelProfile profile = c.profile();
  const auto cells = static_cast<unsigned int>(c.model.cells(c.channel.sections));
  continuum::TwoLayerModel model(profile, cells, closures);
  continuum::Vector h = c.initial_state(model);
  dem::ShakingParameters shaking = c.shaking;
  shaking.frequency_rpm = rpm;
  const double drive = shaking.amplitude * shaking.omega() * shaking.omega();
  const auto& psi = c.output.shift_percentages;

  fs::create_directories(dir);
  std::unique_ptr<FieldWriter> fields;
  if (c.output.fields) fields = std::make_unique<FieldWriter>(dir);
  std::ostringstream series;
  series << "# time [sqrt(d_s/g)], sigma_s, ybar_s(psi) for psi [%] =";
  for (double p : psi) series << " " << p;
  series << ", P' [rho_s g], energy, min h [d_s]\ntime,sigma_s";
  for (double p : psi) series << ",ybar_s_" << p;
  series << ",pressure_gradient,energy,min_h\n";
  series.precision(10);
  double last_print = wall_now();
  auto observe = [&](double t, const continuum::Vector& y) {
    const auto d = continuum::diagnose(model, y, c.channel.sections, psi, drive);
    series << t << "," << d.segregation_index;
    for (double s : d.scaled_shift) series << "," << s;
    series << "," << d.pressure_gradient << "," << model.energy(y) << "," << model.min_thickness(y)
           << "\n";
    if (fields) fields->write(model, y, t);
    if (!quiet && wall_now() - last_print > 2.0) {
      last_print = wall_now();
      std::printf("  [%g rpm] t = %.4g of at most %.4g, sigma_s = %.4f\n", rpm, t, c.time.end_time,
                  d.segregation_index);
      std::fflush(stdout);
    }
  };

  FrequencyResult r;
  r.rpm = rpm;
  try {
    r.report = continuum::integrate(model, h, c.time, observe);
  } catch (...) {
    write_file_atomically((dir / "time_series.csv").string(), series.str());
    throw;
  }
  write_file_atomically((dir / "time_series.csv").string(), series.str());
  r.final = continuum::diagnose(model, h, c.channel.sections, psi, drive);
  r.steady_time = r.report.steady ? r.report.time : -1;

  std::ostringstream prof;
  prof.precision(10);
  prof << "# final state at t = " << r.report.time
       << "; lengths in d_s, P in rho_s g d_s\ny,width,h_b,h_s,surface,interface,P\n";
  for (unsigned int i = 0; i < model.nodes(); ++i) {
    const double hb = h[model.index(big_layer, i)], hs = h[model.index(small_layer, i)];
    prof << model.node_positions()[i] << "," << model.width_at_node(i) << "," << hb << "," << hs
         << "," << hb + hs << "," << hs << "," << closures.pressure_ratio() * hb << "\n";
  }
  write_file_atomically((dir / "profile.csv").string(), prof.str());
  r.seconds = wall_now() - t0;
  for (continuum::Layer l : {big_layer, small_layer}) r.relaxation[l] = model.relaxation_time(h, l);

  r.broken = continuum::invariant_violations(r.report, model.energy(h), c.time.relative_tolerance);
  std::string broken;
  for (const std::string& b : r.broken) broken += (broken.empty() ? "" : "; ") + b;

  io::Json j, inv, shift, relax;
  auto finite_or_nan = [](double v) { return std::isfinite(v) ? v : NAN; };
  relax.set("big", finite_or_nan(r.relaxation[big_layer]))
      .set("small", finite_or_nan(r.relaxation[small_layer]))
      .set("frozen_big", frozen(r, big_layer))
      .set("frozen_small", frozen(r, small_layer));
  for (std::size_t k = 0; k < psi.size(); ++k)
    shift.set(io::format_number(psi[k]), r.final.scaled_shift[k]);
  inv.set("max_volume_error_big", r.report.max_volume_error[big_layer])
      .set("max_volume_error_small", r.report.max_volume_error[small_layer])
      .set("min_thickness", r.report.min_thickness)
      .set("max_energy_rise", r.report.max_energy_rise)
      .set("final_energy", model.energy(h))
      .set("relative_tolerance", c.time.relative_tolerance)
      .set("positivity_rejections", static_cast<long long>(r.report.positivity_rejections))
      .set("positivity_projections", static_cast<long long>(r.report.projections))
      .set("max_projected_fraction", r.report.max_projected_fraction)
      .set("all_hold", r.broken.empty())
      .set("broken", broken);
  j.set("status", r.broken.empty() ? "ok" : "invariant broken")
      .set("frequency_rpm", rpm)
      .set("cells", static_cast<int>(model.nodes() - 1))
      .set("geometry", c.model.geometry)
      .set("time", r.report.time)
      .set("steady", r.report.steady)
      .set("time_to_steady", r.report.steady ? r.report.time : NAN)
      .set("relaxation_time", relax)
      .set("segregation_index", r.final.segregation_index)
      .set("scaled_shift", shift)
      .set("pressure_gradient", r.final.pressure_gradient)
      .set("scaled_pressure_gradient", r.final.scaled_gradient)
      .set("kappa", r.final.kappa)
      .set("steps", static_cast<long long>(r.report.steps))
      .set("failed_steps", static_cast<long long>(r.report.failed_steps))
      .set("newton_iterations", static_cast<long long>(r.report.newton_iterations))
      .set("newton_failures", static_cast<long long>(r.report.newton_failures))
      .set("jacobian_setups", static_cast<long long>(r.report.jacobian_setups))
      .set("wall_seconds", r.seconds)
      .set("invariants", inv);
  write_file_atomically((dir / "summary.json").string(), j.str() + "\n");
  return r;
}

} // namespace

std::string continuum_parameters(const JobOptions& opt) {
  Declared d;
  parse(d, opt);
  return d.file.print();
}

int run_continuum_job(const JobOptions& opt) {
  const double t_start = wall_now();
  auto d = std::make_unique<Declared>();
  io::ContinuumCase& c = d->c;
  fs::path dir;
  try {
    parse(*d, opt);
    const std::string case_dir =
        opt.case_file.empty() ? "" : fs::path(opt.case_file).parent_path().string();
    c.prepare(case_dir);
    dir = opt.output_dir.empty() ? fs::path(c.output.directory) : fs::path(opt.output_dir);
    if (opt.validate_only) {
      std::printf("%s: valid (%s, %d sections, %zu frequencies)\n",
                  opt.case_file.empty() ? "default case" : opt.case_file.c_str(),
                  c.model.geometry.c_str(), c.channel.sections, c.frequencies().size());
      return 0;
    }
    if (fs::exists(dir) && !fs::is_empty(dir) && !opt.force)
      throw io::ParameterError("output directory " + dir.string() +
                               " exists and is not empty (use --force to overwrite)");
  } catch (const io::ParameterError& e) {
    std::fprintf(stderr, "ratchet: parameter error: %s\n", e.what());
    return 2;
  }
  // A few hundred unknowns in 1D: deal.II's thread pool for vector operations costs more than
  // it gives (measured: about a fifth of the run time spent in TBB and sched_yield).
  dealii::MultithreadInfo::set_thread_limit(1);
  if (opt.force && fs::exists(dir)) {
    // Only what a continuum run writes: --force on a folder with other files keeps them.
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      const bool ours = name == "parameters.prm" || name == "summary.json" ||
                        name == "time_series.csv" || name == "profile.csv" || name == "sweep.csv" ||
                        name == "fields.pvd" ||
                        (name.rfind("fields_", 0) == 0 && entry.path().extension() == ".vtu") ||
                        (entry.is_directory() && name.size() > 1 && name[0] == 'N' &&
                         fs::exists(entry.path() / "summary.json"));
      if (ours) fs::remove_all(entry.path());
    }
  }
  fs::create_directories(dir);
  write_file_atomically((dir / "parameters.prm").string(), d->file.print());

  const auto frequencies = c.frequencies();
  const bool sweep = frequencies.size() > 1;
  std::printf("Ratchet %s continuum: %s, %d sections, %d cells, %zu frequenc%s\n", kVersion,
              c.model.geometry.c_str(), c.channel.sections,
              static_cast<int>(c.model.cells(c.channel.sections)), frequencies.size(),
              sweep ? "ies" : "y");
  std::vector<FrequencyResult> results;
  try {
    for (double rpm : frequencies) {
      char sub[32];
      std::snprintf(sub, sizeof sub, "N%g", rpm);
      results.push_back(run_frequency(c, rpm, sweep ? dir / sub : dir, opt.quiet));
      const FrequencyResult& r = results.back();
      std::printf("  N = %6.1f rpm: sigma_s = %.4f, P' = %.4e, kappa = %.4g, %s at t = %.4g, "
                  "%ld steps, %.3f s\n",
                  rpm, r.final.segregation_index, r.final.pressure_gradient, r.final.kappa,
                  r.report.steady ? "steady" : "NOT steady", r.report.time, r.report.steps,
                  r.seconds);
      for (continuum::Layer l : {big_layer, small_layer})
        if (frozen(r, l))
          std::printf("    note: the %s layer relaxes on t ~ %.2g, over 100 x the time reached: "
                      "effectively frozen at this N (sigma_s is that of the state reached)\n",
                      l == big_layer ? "big" : "small", r.relaxation[l]);
      for (const std::string& b : r.broken)
        std::fprintf(stderr, "ratchet: N = %g rpm: invariant broken: %s\n", rpm, b.c_str());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: continuum run failed: %s\n", e.what());
    io::Json j;
    j.set("status", "failed").set("error", e.what());
    write_file_atomically((dir / "summary.json").string(), j.str() + "\n");
    return 1;
  }
  if (sweep) {
    std::ostringstream csv;
    csv.precision(10);
    csv << "frequency_rpm,sigma_s,pressure_gradient,scaled_pressure_gradient,kappa,steady,"
           "time_to_steady,steps,wall_seconds\n";
    std::size_t best = 0;
    for (std::size_t k = 0; k < results.size(); ++k) {
      const auto& r = results[k];
      csv << r.rpm << "," << r.final.segregation_index << "," << r.final.pressure_gradient << ","
          << r.final.scaled_gradient << "," << r.final.kappa << "," << r.report.steady << ","
          << r.steady_time << "," << r.report.steps << "," << r.seconds << "\n";
      if (r.final.segregation_index > results[best].final.segregation_index) best = k;
    }
    write_file_atomically((dir / "sweep.csv").string(), csv.str());
    io::Json j;
    j.set("status", "ok")
        .set("best_frequency_rpm", results[best].rpm)
        .set("best_segregation_index", results[best].final.segregation_index)
        .set("frequencies", static_cast<int>(results.size()))
        .set("wall_seconds", wall_now() - t_start);
    write_file_atomically((dir / "summary.json").string(), j.str() + "\n");
    std::printf("best N = %g rpm (sigma_s = %.4f)\n", results[best].rpm,
                results[best].final.segregation_index);
  }
  std::printf("done in %.3f s; output in %s\n", wall_now() - t_start, dir.c_str());
  // A run that broke an invariant wrote its results (to look at) but must not pass as fine.
  for (const auto& r : results)
    if (!r.broken.empty()) {
      std::fprintf(stderr, "ratchet: invariants broken (see invariants in summary.json): the "
                           "results are not trustworthy; try a tighter time/relative tolerance\n");
      return 3;
    }
  return 0;
}

} // namespace ratchet

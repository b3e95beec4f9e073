// SPDX-License-Identifier: MIT
#include "dem/grain_store.h"

#include "coupling/base/units.h"

namespace ratchet::dem {

void SpeciesParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "grains");
  r.add("size ratio", size_ratio, "-", 1.0, 4.0, "Diameter of big grains over small (d_s = 1).");
  r.add("density ratio", density_ratio, "-", 0.1, 10.0, "Density of big grains over small.");
  r.add("small count", small_count, "grains", 0, 10000000, "Number of small grains n_s.");
  r.add("big count", big_count, "grains", 0, 10000000, "Number of big grains n_b.");
}

double SpeciesParameters::mass(Species s) const {
  const double d = diameter(s);
  return (s == small ? 1.0 : density_ratio) * units::pi * d * d * d / 6.0;
}

double SpeciesParameters::inertia(Species s) const {
  const double r = 0.5 * diameter(s);
  return 0.4 * mass(s) * r * r;
}

void GrainStore::add(const SpeciesParameters& sp, Species s, double px, double py, double pz,
                     double pvx, double pvy, double pvz) {
  id.push_back(static_cast<std::uint32_t>(x.size()));
  x.push_back(px), y.push_back(py), z.push_back(pz);
  vx.push_back(pvx), vy.push_back(pvy), vz.push_back(pvz);
  wx.push_back(0), wy.push_back(0), wz.push_back(0);
  radius.push_back(0.5 * sp.diameter(s));
  mass.push_back(sp.mass(s));
  inv_mass.push_back(1.0 / sp.mass(s));
  inv_inertia.push_back(1.0 / sp.inertia(s));
  species.push_back(s);
  resize_forces();
}

namespace {
template <class T> void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
template <class T> void swap_remove(std::vector<T>& v, std::size_t i) {
  v[i] = v.back();
  v.pop_back();
}
} // namespace

void GrainStore::reorder(const std::vector<std::uint32_t>& order) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inv_mass, &inv_inertia})
    permute(*v, order);
  permute(species, order);
  permute(id, order);
}

void GrainStore::remove(std::size_t i) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inv_mass, &inv_inertia})
    swap_remove(*v, i);
  swap_remove(species, i);
  swap_remove(id, i);
}

void GrainStore::resize_forces() {
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->resize(x.size(), 0.0);
}

std::size_t GrainStore::count(Species s) const {
  std::size_t n = 0;
  for (auto sp : species) n += (sp == s);
  return n;
}

} // namespace ratchet::dem

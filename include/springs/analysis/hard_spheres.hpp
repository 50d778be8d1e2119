#pragma once
/// \file hard_spheres.hpp
/// Theory of the hard-sphere gas (bonus exercise 3, section 3.8) that the measured pressure and
/// temperature are compared with: the equation of state (virial, Carnahan-Starling, the walls'
/// finite-box term), Enskog's collision rate and the adiabat. SI units: m, s, kg, J, K, Pa; V is
/// a centre volume (scenes/gas_box.hpp).

#include <springs/constants.hpp>

#include <cmath>

namespace springs::analysis {

inline constexpr double boltzmann = 1.380649e-23;  ///< k [J/K] (exact in the 2019 SI)

/// Volume of one sphere in Dim dimensions (area of a disc in 2D) [m^Dim].
template <int Dim>
double sphere_volume(double r) {
  return Dim == 3 ? 4.0 / 3.0 * pi * r * r * r : pi * r * r;
}

/// Packing fraction eta = N v_sphere / V.
template <int Dim>
double packing_fraction(long n, double radius, double volume) {
  return static_cast<double>(n) * sphere_volume<Dim>(radius) / volume;
}

/// Second virial coefficient of hard spheres of diameter sigma, B2 = 2 pi sigma^3 / 3
/// (hard discs: pi sigma^2 / 2) [m^Dim]: P V / (N k T) = 1 + B2 N / V + ...
template <int Dim>
double second_virial(double sigma) {
  return Dim == 3 ? 2.0 / 3.0 * pi * sigma * sigma * sigma : 0.5 * pi * sigma * sigma;
}

/// Compressibility Z = P V / (N k T) of hard spheres by Carnahan-Starling,
/// Z = (1 + eta + eta^2 - eta^3) / (1 - eta)^3 (hard discs: Henderson, (1 + eta^2/8) / (1 - eta)^2).
template <int Dim>
double compressibility(double eta) {
  if (Dim == 3) return (1.0 + eta + eta * eta - eta * eta * eta) / std::pow(1.0 - eta, 3);
  return (1.0 + eta * eta / 8.0) / ((1.0 - eta) * (1.0 - eta));
}

/// Z of N hard spheres in a closed cube of centre side L_c at low density, the walls included:
/// the pair term of the configuration integral counts only partners inside the box, which cuts
/// each wall's layer of depth sigma out of the excluded volume; -dF/dV then gives
///   Z = 1 + B2 (N - 1) / V (1 - c sigma / L_c) + B3 (N / V)^2,
/// c = 3/2 (3D, cube) or 8/pi (2D, square), B3 = 5/8 B2^2 (3D) or (4/3 - sqrt(3)/pi) B2^2 (2D).
/// Edges and corners (order (sigma/L_c)^2) are left out.
template <int Dim>
double finite_box_compressibility(long n, double sigma, double centre_side) {
  const double v = std::pow(centre_side, Dim);
  const double b2 = second_virial<Dim>(sigma);
  const double c = Dim == 3 ? 1.5 : 8.0 / pi;
  const double b3 = (Dim == 3 ? 5.0 / 8.0 : 4.0 / 3.0 - std::sqrt(3.0) / pi) * b2 * b2;
  const double density = static_cast<double>(n) / v;
  return 1.0 + b2 * static_cast<double>(n - 1) / v * (1.0 - c * sigma / centre_side) + b3 * density * density;
}

/// Pair-contact value of the radial distribution function that goes with it,
/// chi = (1 - eta/2) / (1 - eta)^3 (discs: (1 - 7 eta/16) / (1 - eta)^2).
template <int Dim>
double contact_value(double eta) {
  if (Dim == 3) return (1.0 - 0.5 * eta) / std::pow(1.0 - eta, 3);
  return (1.0 - 7.0 / 16.0 * eta) / ((1.0 - eta) * (1.0 - eta));
}

/// Enskog's mean time between pair collisions of one sphere, 1 / Gamma, with
/// Gamma = 4 n sigma^2 sqrt(pi k T / m) chi (3D; 2D: 2 n sigma sqrt(pi k T / m) chi) [s].
template <int Dim>
double mean_free_time(double density, double sigma, double temperature, double mass, double eta) {
  const double speed = std::sqrt(pi * boltzmann * temperature / mass);
  const double gamma = (Dim == 3 ? 4.0 * sigma * sigma : 2.0 * sigma) * density * speed * contact_value<Dim>(eta);
  return 1.0 / gamma;
}

/// T_final / T_0 along a reversible adiabat from centre volume v0 to v1 of a gas whose pressure
/// is P = N k T z(V) / V: dE = -P dV with E = (Dim/2) N k T gives
///   d ln T / d ln V = -(2/Dim) z(V),
/// integrated by Simpson's rule in ln V (z = 1 gives the ideal T V^(2/Dim) = const).
template <int Dim, class Compressibility>
double adiabat_temperature_ratio_of(double v0, double v1, const Compressibility& z) {
  const int steps = 512;  // even; the integrand is smooth in ln V, Simpson's error ~ h^4
  const double a = std::log(v0), b = std::log(v1), h = (b - a) / steps;
  double sum = 0.0;
  for (int k = 0; k <= steps; ++k) sum += (k == 0 || k == steps ? 1.0 : (k % 2 ? 4.0 : 2.0)) * z(std::exp(a + k * h));
  return std::exp(-(2.0 / Dim) * sum * h / 3.0);
}

/// The adiabat of bulk hard spheres, z = Carnahan-Starling's Z(eta(V)); `ideal`: z = 1.
template <int Dim>
double adiabat_temperature_ratio(long n, double radius, double v0, double v1, bool ideal = false) {
  if (ideal) return std::pow(v0 / v1, 2.0 / Dim);
  return adiabat_temperature_ratio_of<Dim>(
      v0, v1, [&](double v) { return compressibility<Dim>(packing_fraction<Dim>(n, radius, v)); });
}

/// The adiabat of N hard spheres in a closed cube (z = finite_box_compressibility of its centre
/// side V^(1/Dim)): the pressure the walls work against, so the one a slow compression follows.
template <int Dim>
double closed_box_adiabat_temperature_ratio(long n, double radius, double v0, double v1) {
  return adiabat_temperature_ratio_of<Dim>(
      v0, v1, [&](double v) { return finite_box_compressibility<Dim>(n, 2.0 * radius, std::pow(v, 1.0 / Dim)); });
}

/// Temperature from the kinetic energy, T = 2 E_k / (Dim N k) [K].
template <int Dim>
double temperature_of(double kinetic_energy, long n) {
  return 2.0 * kinetic_energy / (Dim * static_cast<double>(n) * boltzmann);
}

}  // namespace springs::analysis

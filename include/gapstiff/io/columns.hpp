/// @file
/// The column schema of every CSV file the project reads or writes: each column's name as it
/// stands in the header, the quantity, its unit and its meaning. The unit of a dimensional
/// quantity is part of the column's name (`sigma3_kPa`, `G_MPa`): a reader takes a stress, a
/// modulus or a velocity under any of its unit suffixes and scales it to SI, and refuses a name
/// without one. A field may have aliases, other stems as labs write them (`sigma_kPa`,
/// `Gmax_MPa`), taking the same unit suffixes.
/// - lab_fields: what gapstiff-calibrate reads (one row per test);
/// - state_fields: what gapstiff-evaluate --states reads (one row per state);
/// - dem_series_columns: what gapstiff-dem-series writes, in file order (its model inputs are
///   what the readers take from it; its other columns are known and not read);
/// - residual_columns, evaluation_columns: what gapstiff-calibrate --residuals and
///   gapstiff-evaluate --csv write.
/// Plain declarations only: no reading or writing here (header.hpp binds a header to them).
#pragma once

#include <cstddef>
#include <iterator>
#include <string_view>

namespace gapstiff::io {

/// One unit a quantity may be given in: the suffix of the column name and its factor to SI.
struct UnitSuffix {
  std::string_view suffix;
  double to_si;
};

/// Stresses: sigma3_Pa, sigma3_kPa, sigma3_MPa.
inline constexpr UnitSuffix stress_units[] = {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}};
/// Moduli: G_Pa, G_MPa, G_GPa.
inline constexpr UnitSuffix modulus_units[] = {{"Pa", 1.0}, {"MPa", 1e6}, {"GPa", 1e9}};
/// Velocities: Vs_mps, Vs_m_per_s.
inline constexpr UnitSuffix velocity_units[] = {{"mps", 1.0}, {"m_per_s", 1.0}};

/// The units a suffixed field takes (none: the name is the field's name alone).
enum class UnitFamily { none, stress, modulus, velocity };

/// Other stems of a field, as labs write them; each takes the field's unit suffixes.
struct Aliases {
  const std::string_view* stems = nullptr;
  std::size_t count = 0;
};

/// The confining stress as sigma_<unit> and, for isotropic tests, the mean effective stress
/// p_<unit> (equal to sigma3 when the three principal stresses are equal).
inline constexpr std::string_view confining_stress_aliases[] = {"sigma", "p"};
/// The small-strain shear modulus as Gmax_<unit> or G0_<unit>.
inline constexpr std::string_view modulus_aliases[] = {"Gmax", "G0"};

/// A quantity a reader takes from a column.
struct Field {
  std::string_view name;  ///< the column name, or its stem before "_<unit>" (sigma3, G)
  UnitFamily units;       ///< none: the name alone; else one of the family's suffixes
  std::string_view unit;  ///< the unit of the value once read ("-", "Pa", "kg/m^3", "text")
  std::string_view meaning;
  bool required;
  std::string_view unless{};  ///< not read when this other field is there too
  Aliases aliases{};          ///< other stems that give the field
};

/// A column of a file the project writes: its name (with the unit suffix), the unit and the
/// meaning; `model_input` marks what the readers take from a gapstiff-dem-series file.
struct Column {
  std::string_view name;
  std::string_view unit;
  std::string_view meaning;
  bool model_input;
};

/// What gapstiff-calibrate reads (calibration/dataset.hpp). Of psi_a and phi_a one is required;
/// when a file has both, psi_a is read (the mass fraction is the model's input, Eq. 3; phi_a then
/// follows from e and the densities, Eq. 2) and phi_a is not. Of G and Vs exactly one is
/// required: a shear-wave velocity gives G = rho Vs^2 with the bulk density rho, or, without a
/// rho column, the dry density rho_d = rho_s / (1 + e) from the particle densities.
inline constexpr Field lab_fields[] = {
    {"e", UnitFamily::none, "-", "overall void ratio, > 0", true},
    {"psi_a", UnitFamily::none, "-", "coarse mass fraction, in [0, 1)", false},
    {"phi_a", UnitFamily::none, "-", "coarse volume fraction, in [0, 1) (when psi_a is absent)",
     false, "psi_a"},
    {"sigma3",
     UnitFamily::stress,
     "Pa",
     "overall effective confining stress (p: mean effective stress of an isotropic test), > 0",
     true,
     {},
     {std::data(confining_stress_aliases), std::size(confining_stress_aliases)}},
    {"G",
     UnitFamily::modulus,
     "Pa",
     "measured small-strain shear modulus, > 0",
     false,
     {},
     {std::data(modulus_aliases), std::size(modulus_aliases)}},
    {"Vs", UnitFamily::velocity, "m/s",
     "shear-wave velocity (bender element, resonant column), > 0: G = rho Vs^2", false},
    {"rho", UnitFamily::none, "kg/m^3", "bulk density of the specimen (with Vs), > 0", false},
    {"rho_f", UnitFamily::none, "kg/m^3", "particle density of the fines, > 0", false},
    {"rho_a", UnitFamily::none, "kg/m^3", "particle density of the aggregates, > 0", false},
    {"mu_sigma", UnitFamily::none, "-", "matrix stress ratio sigma3_m / sigma3 (Eq. 12), > 0",
     false},
    {"e_max_a", UnitFamily::none, "-", "loosest void ratio of the aggregates (flags phi_hat)",
     false},
    {"e_min_a", UnitFamily::none, "-",
     "densest void ratio of the aggregates: phi_tilde = 1/(1 + e_min_a), one value", false},
    {"group", UnitFamily::none, "text", "free text (a test series, a density)", false},
};

/// What gapstiff-evaluate --states reads (io/state_table.hpp).
inline constexpr Field state_fields[] = {
    {"e", UnitFamily::none, "-", "overall void ratio, > 0", true},
    {"psi_a", UnitFamily::none, "-", "coarse mass fraction, in [0, 1)", true},
    {"sigma3", UnitFamily::stress, "Pa", "overall effective confining stress, > 0", true},
    {"label", UnitFamily::none, "text", "name of the state in the output", false},
    {"preset", UnitFamily::none, "text", "Table 2 row whose constants the state takes", false},
    {"mu_sigma", UnitFamily::none, "-", "matrix stress ratio sigma3_m / sigma3 (Eq. 12)", false},
    {"rho_f", UnitFamily::none, "kg/m^3", "particle density of the fines", false},
    {"rho_a", UnitFamily::none, "kg/m^3", "particle density of the aggregates", false},
    {"e_max_a", UnitFamily::none, "-", "loosest void ratio of the aggregates (flags phi_hat)",
     false},
};

/// The columns of a gapstiff-dem-series CSV, in file order. The model inputs are e, psi_a,
/// sigma3_kPa, G_MPa and mu_sigma; every other column is known to the readers and not read.
inline constexpr Column dem_series_columns[] = {
    {"case", "text", "case name of the paper's Table 1 (S1-psi8.1, ...)", false},
    {"series", "-", "Table 1 series (1, 2, 3; 0 for the extra loose fines)", false},
    {"matrix", "text", "fines preparation: dense, medium or loose", false},
    {"aggregate_shape", "text", "none, sphere or natural (123-sphere clump)", false},
    {"n_fines_initial", "-", "fines before the aggregates are inserted", false},
    {"seed", "-", "random seed of the case", false},
    {"mu_prep", "-", "friction of the fines preparation", false},
    {"density_scale", "-", "density scaling for quasi-statics", false},
    {"sigma3_target_kPa", "kPa", "target confining stress of the state", false},
    {"e", "-", "overall void ratio, from the particles' volumes", true},
    {"e_m", "-", "matrix void ratio (Eq. 3), from the volumes", false},
    {"phi_a", "-", "coarse volume fraction (Eq. 2), from the volumes", false},
    {"psi_a", "-", "coarse mass fraction, from the masses", true},
    {"N_f", "-", "fines in the specimen", false},
    {"N_a", "-", "aggregates in the specimen", false},
    {"sigma3_kPa", "kPa", "mean lateral stress", true},
    {"p_kPa", "kPa", "mean stress", false},
    {"G_MPa", "MPa", "shear modulus of the probe, G = q / (3 eps_s) (Eq. 7)", true},
    {"G_half_strain_MPa", "MPa", "G at half the probe strain (linearity check)", false},
    {"probe_strain", "-", "axial strain of the dynamic probe", false},
    {"sigma3_m_kPa", "kPa", "lateral stress of the matrix phase (Eq. 5)", false},
    {"sigma3_a_kPa", "kPa", "lateral stress of the aggregate phase (Eq. 5)", false},
    {"mu_sigma", "-", "matrix stress ratio sigma3_m / sigma3 (Eq. 12)", true},
    {"cn_total", "-", "coordination number 2 N_c / (N_f + N_a)", false},
    {"cn_ff", "-", "fine-fine coordination number 2 N_ff / N_f", false},
    {"cn_fa", "-", "fine-coarse coordination number N_fa / N_f", false},
    {"sliding_percent", "%", "sliding contacts at the end of the probe", false},
    {"beta_total", "-", "contact anisotropy, all contacts (Eqs. 8-9)", false},
    {"beta_ff", "-", "contact anisotropy, fine-fine contacts", false},
    {"beta_fa", "-", "contact anisotropy, fine-coarse contacts", false},
    {"unbalanced", "-", "unbalanced force ratio at the state", false},
    {"steps", "-", "time steps of the state: steps_insertion to steps_settle", false},
    {"wall_s", "s", "wall time of the state", false},
    {"paper_psi_a", "-", "Table 1's psi_a", false},
    {"paper_e", "-", "Table 1's e", false},
    {"paper_phi_a", "-", "Table 1's phi_a", false},
    {"paper_N_f", "-", "Table 1's fines count", false},
    {"paper_N_a", "-", "Table 1's aggregate count", false},
    {"probe", "text", "probes run: static, dynamic or both", false},
    {"G_static_MPa", "MPa", "triaxial G of the static (contact-network) probe", false},
    {"G_static_iso_MPa", "MPa", "isotropic projection of the static stiffness: G", false},
    {"K_static_iso_MPa", "MPa", "isotropic projection of the static stiffness: K", false},
    {"static_anisotropy", "-", "|C - C_iso| / |C| of the static stiffness (Mandel norm)", false},
    {"G_dynamic_MPa", "MPa", "G of the dynamic probe", false},
    {"static_s", "s", "wall time of the static probe", false},
    {"static_rattlers", "-", "bodies the static probe removed as rattlers", false},
    {"steps_matrix", "-", "time steps of the fines matrix's compaction and equilibrium", false},
    {"steps_insertion", "-", "time steps of the aggregates' insertion (first state of a case)",
     false},
    {"steps_reequilibration", "-", "time steps at 10 kPa after the insertion (first state)", false},
    {"steps_servo", "-", "time steps of the servo to the state's stress (friction mu_prep)", false},
    {"steps_settle", "-", "time steps settling at the stress with the probe friction", false},
    {"steps_probe", "-", "time steps of the dynamic probe (0: static probe only)", false},
};

/// The columns of gapstiff-calibrate --residuals, in file order.
inline constexpr Column residual_columns[] = {
    {"line", "-", "line of the row in the input file", false},
    {"group", "text", "the row's group", false},
    {"e", "-", "overall void ratio", false},
    {"e_m", "-", "matrix void ratio (Eq. 3)", false},
    {"psi_a", "-", "coarse mass fraction", false},
    {"phi_a", "-", "coarse volume fraction (Eq. 2)", false},
    {"sigma3_kPa", "kPa", "overall effective confining stress", false},
    {"G_MPa", "MPa", "measured shear modulus", false},
    {"G_model_MPa", "MPa", "the fitted model's shear modulus", false},
    {"residual_ln", "-", "ln G measured - ln G model", false},
    {"relative_error", "-", "G model / G measured - 1", false},
    {"used_in", "text", "the fit stage that used the row: matrix, structure or joint", false},
};

/// The columns of gapstiff-evaluate --csv, in file order (SI units).
inline constexpr Column evaluation_columns[] = {
    {"label", "text", "the state's label", false},
    {"preset", "text", "the Table 2 row whose constants were used", false},
    {"psi_a", "-", "coarse mass fraction", false},
    {"sigma3_Pa", "Pa", "overall effective confining stress", false},
    {"e", "-", "overall void ratio", false},
    {"e_m", "-", "matrix void ratio (Eq. 3)", false},
    {"phi_a", "-", "coarse volume fraction (Eq. 2)", false},
    {"G_m_Pa", "Pa", "matrix shear modulus (Eqs. 10-12)", false},
    {"xi", "-", "structure variable (Eq. 16)", false},
    {"G_Pa", "Pa", "overall shear modulus (Eq. 17)", false},
    {"structure", "text", "matrix-sustained, transitional or aggregate-sustained", false},
};

}  // namespace gapstiff::io

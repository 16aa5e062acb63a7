// gapstiff-evaluate: the homogenized small-strain shear modulus (Eq. 12 + 17) for one state given
// on the command line, or for every row of a CSV of states.
//
//   gapstiff-evaluate --preset dem-spherical --e 0.517 --psi-a 0.289 --sigma3-kPa 100
//   gapstiff-evaluate --states examples/data/table1-states.csv [--csv]
//
// CSV columns: e, psi_a, one of sigma3_Pa / sigma3_kPa / sigma3_MPa; optional label, preset,
// mu_sigma, rho_f, rho_a, e_max_a. Exit codes: 0 ok, 2 bad input (one-line message on stderr).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <gapstiff/errors.hpp>
#include <gapstiff/gapstiff.hpp>
#include <gapstiff/io/csv.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace gapstiff;

struct Row {
  std::string label;
  const Preset* preset;
  Parameters<double> parameters;
  Mixture mixture;
  State<double> state;
};

struct ParameterOverrides {
  std::optional<double> A, A_printed, alpha, n, eta, phi_tilde, rho_f, rho_a, e_max_a;
};

Parameters<double> apply(const Preset& preset, const ParameterOverrides& o) {
  Parameters<double> p = preset.parameters;
  if (o.A_printed) p.A = *o.A_printed * A_printed_to_SI;
  if (o.A) p.A = *o.A;
  if (o.alpha) p.alpha = *o.alpha;
  if (o.n) p.n = *o.n;
  if (o.eta) p.eta = *o.eta;
  if (o.phi_tilde) p.phi_tilde = *o.phi_tilde;
  return p;
}

/// The preset `key`, or input_error naming `source` (and its line, 0 for an option).
const Preset& preset_or_throw(const std::string& key, const std::string& source,
                              std::size_t line = 0) {
  const Preset* p = presets::find(key);
  if (p == nullptr) {
    std::string known;
    for (const Preset& q : presets::table2)
      known += (known.empty() ? "" : ", ") + std::string(q.key);
    throw input_error(source, line, 0, "unknown preset '" + key + "' (known: " + known + ")");
  }
  return *p;
}

std::vector<Row> read_states(const std::string& file, const Preset& default_preset,
                             const ParameterOverrides& o) {
  const io::CsvTable t = io::read_csv(file);
  auto need = [&](const char* name) {
    const long c = t.column(name);
    if (c < 0)
      throw input_error(file, t.header_line, 0,
                        std::string("missing required column '") + name + "'");
    return c;
  };
  const long c_e = need("e");
  const long c_psi = need("psi_a");
  long c_sigma = -1;
  double sigma_unit = 0.0;
  for (const auto& [name, unit] :
       {std::pair{"sigma3_Pa", units::Pa}, std::pair{"sigma3_kPa", units::kPa},
        std::pair{"sigma3_MPa", units::MPa}}) {
    const long c = t.column(name);
    if (c < 0) continue;
    if (c_sigma >= 0) throw input_error(file, t.header_line, c + 1, "more than one sigma3 column");
    c_sigma = c;
    sigma_unit = unit;
  }
  if (c_sigma < 0) {
    throw input_error(file, t.header_line, 0,
                      "missing a confining-stress column (sigma3_Pa, sigma3_kPa or sigma3_MPa)");
  }
  const long c_label = t.column("label"), c_preset = t.column("preset"),
             c_mu = t.column("mu_sigma");
  const long c_rf = t.column("rho_f"), c_ra = t.column("rho_a"), c_emax = t.column("e_max_a");
  if (t.rows.empty()) throw input_error(file, t.header_line, 0, "no data rows after the header");
  std::vector<Row> rows;
  for (const io::CsvRecord& r : t.rows) {
    const Preset& preset =
        c_preset >= 0 ? preset_or_throw(r.fields[static_cast<std::size_t>(c_preset)], file, r.line)
                      : default_preset;
    Mixture m{io::parse_number(t, r, c_psi), o.rho_f.value_or(preset.rho_f),
              o.rho_a.value_or(preset.rho_a), o.e_max_a};
    if (c_rf >= 0) m.rho_f = io::parse_number(t, r, c_rf);
    if (c_ra >= 0) m.rho_a = io::parse_number(t, r, c_ra);
    if (c_emax >= 0) m.e_max_a = io::parse_number(t, r, c_emax);
    const double mu = c_mu >= 0 ? io::parse_number(t, r, c_mu) : 1.0;
    State<double> s{io::parse_number(t, r, c_e), io::parse_number(t, r, c_sigma) * sigma_unit, mu};
    rows.push_back(Row{c_label >= 0 ? r.fields[c_label] : "row " + std::to_string(rows.size() + 1),
                       &preset, apply(preset, o), m, s});
    // Refuse an invalid row here, naming its line.
    const Diagnostic d = check_inputs(rows.back().parameters, m, s);
    if (!d.ok()) throw input_error(file, r.line, 0, d.message());
  }
  return rows;
}

void print_table(const std::vector<Row>& rows, const std::vector<Evaluation>& ev) {
  std::printf("%-22s %-15s %7s %9s %7s %7s %7s %10s %7s %10s  %s\n", "state", "preset", "psi_a",
              "sigma3", "e", "e_m", "phi_a", "G_m", "xi", "G", "structure");
  std::printf("%-22s %-15s %7s %9s %7s %7s %7s %10s %7s %10s\n", "", "", "[-]", "[kPa]", "[-]",
              "[-]", "[-]", "[MPa]", "[-]", "[MPa]");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Evaluation& r = ev[i];
    std::printf("%-22s %-15s %7.4f %9.1f %7.4f %7.4f %7.4f %10.2f %7.4f %10.2f  %s\n",
                rows[i].label.c_str(), std::string(rows[i].preset->key).substr(0, 15).c_str(),
                r.psi_a, r.sigma3 / units::kPa, r.e, r.e_m, r.phi_a, r.G_m / units::MPa, r.xi,
                r.G / units::MPa, to_string(r.regime));
  }
}

void print_csv(const std::vector<Row>& rows, const std::vector<Evaluation>& ev) {
  std::printf("label,preset,psi_a,sigma3_Pa,e,e_m,phi_a,G_m_Pa,xi,G_Pa,structure\n");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Evaluation& r = ev[i];
    std::printf("%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s\n", rows[i].label.c_str(),
                std::string(rows[i].preset->key).c_str(), r.psi_a, r.sigma3, r.e, r.e_m, r.phi_a,
                r.G_m, r.xi, r.G, to_string(r.regime));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gapstiff-evaluate: small-strain shear modulus G of a gap-graded soil (Shi et al., "
      "Eq. 12 + 17) for one state or a CSV of states"};
  std::string preset_key = "dem-spherical", states_file;
  std::optional<double> e, psi_a, sigma3_kPa;
  double mu_sigma = 1.0;
  bool csv = false;
  ParameterOverrides o;
  app.add_option("--preset", preset_key,
                 "Table 2 row: dem-spherical, dem-natural, "
                 "gonzalez-hurtado-newson, ruan-et-al")
      ->capture_default_str();
  app.add_option("--states", states_file,
                 "CSV of states (columns e, psi_a, sigma3_kPa|_Pa|_MPa; "
                 "optional label, preset, mu_sigma, rho_f, rho_a, e_max_a)");
  app.add_option("--e", e, "overall void ratio [-]");
  app.add_option("--psi-a", psi_a, "coarse mass fraction [-], 0 <= psi_a < 1");
  app.add_option("--sigma3-kPa", sigma3_kPa, "effective confining stress [kPa]");
  app.add_option("--mu-sigma", mu_sigma, "stress ratio sigma3_m / sigma3 (Eq. 12)")
      ->capture_default_str();
  app.add_option("--A", o.A, "Hardin coefficient A, SI (dimensionless; = 1000 x Table 2's value)");
  app.add_option("--A-printed", o.A_printed, "A in Table 2's units (MPa/kPa)");
  app.add_option("--alpha", o.alpha, "void-ratio exponent alpha");
  app.add_option("--n", o.n, "stress exponent n");
  app.add_option("--eta", o.eta, "structure parameter eta");
  app.add_option("--phi-tilde", o.phi_tilde, "densest packing fraction of the aggregates");
  app.add_option("--rho-f", o.rho_f, "particle density of the fines [kg/m^3] (default: preset's)");
  app.add_option("--rho-a", o.rho_a,
                 "particle density of the aggregates [kg/m^3] (default: preset's)");
  app.add_option("--e-max-a", o.e_max_a,
                 "loosest void ratio of the aggregates (flags phi_a > phi_hat)");
  app.add_flag("--csv", csv, "machine-readable CSV output (SI units, full precision)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& ex) {
    return app.exit(ex) == 0 ? 0 : 2;
  }
  try {
    const Preset& preset = preset_or_throw(preset_key, "--preset");
    std::vector<Row> rows;
    if (!states_file.empty()) {
      if (e || psi_a || sigma3_kPa)
        throw input_error("--states",
                          "give either --states FILE or --e/--psi-a/--sigma3-kPa, not both");
      rows = read_states(states_file, preset, o);
    } else {
      if (!e || !psi_a || !sigma3_kPa) {
        throw input_error(!e       ? "--e"
                          : !psi_a ? "--psi-a"
                                   : "--sigma3-kPa",
                          "one state needs --e, --psi-a and --sigma3-kPa (or give --states FILE)");
      }
      Mixture m{*psi_a, o.rho_f.value_or(preset.rho_f), o.rho_a.value_or(preset.rho_a), o.e_max_a};
      rows.push_back(Row{"command line", &preset, apply(preset, o), m,
                         State<double>{*e, *sigma3_kPa * units::kPa, mu_sigma}});
    }
    std::vector<Evaluation> ev;
    ev.reserve(rows.size());
    for (const Row& r : rows) ev.push_back(evaluate(r.parameters, r.mixture, r.state));
    if (csv)
      print_csv(rows, ev);
    else
      print_table(rows, ev);
    return 0;
  } catch (const std::exception& ex) {
    std::cerr << "gapstiff-evaluate: " << ex.what() << "\n";
    return 2;
  }
}

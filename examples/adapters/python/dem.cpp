// gapstiff._dem: the probe of a packing (gapstiff::dem, dem/packing_probe.hpp) as
// gapstiff-dem-probe makes it, on a LAMMPS data file or a gapstiff checkpoint: loaded, settled
// and probed with the GIL released; Ctrl-C stops it (the library's cancellation hook,
// cancel.hpp, polls Python's signal handlers) with KeyboardInterrupt. The probe writes nothing.
// The result has the program's table and JSON document (dem/probe_report.hpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <gapstiff/dem/packing_probe.hpp>
#include <gapstiff/dem/probe_report.hpp>
#include <gapstiff/dem/scene.hpp>
#include <gapstiff/errors.hpp>
#include <optional>
#include <string>
#include <utility>

#include "errors.hpp"
#include "json.hpp"

namespace py = pybind11;
namespace dem = gapstiff::dem;

namespace gapstiff::python {

namespace {

/// A Cancel that runs Python's signal handlers (taking the GIL) at most every 20 ms of the
/// polls: true when a handler raised (KeyboardInterrupt on Ctrl-C), the exception left set for
/// the caller to raise.
class PythonSignals {
 public:
  bool operator()() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(20)) return false;
    last_ = now;
    const py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// A number given by keyword, refused by name unless finite and > 0 (as the program's options).
double positive(const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw input_error(
        name, "= " + std::string(py::repr(py::float_(value))) + "; allowed: finite and > 0");
  }
  return value;
}

/// The probe of the packing at `path`, as gapstiff-dem-probe's options would set it.
dem::ProbeReport probe(py::handle path_or_checkpoint, const std::optional<std::string>& probe,
                       double shear_modulus, double poisson, double friction, double density_scale,
                       const std::string& type_map, const std::string& units,
                       std::optional<double> sigma3, double probe_strain, std::uint64_t probe_steps,
                       bool settle, std::uint64_t settle_max) {
  const std::string path =
      py::module_::import("os").attr("fsdecode")(path_or_checkpoint).cast<std::string>();
  dem::PackingProbeSettings settings;
  settings.source = path;
  settings.friction = friction;
  settings.density_scale = positive("density_scale", density_scale);
  settings.sigma3 = sigma3 ? positive("sigma3", *sigma3) : -1.0;
  settings.settle = settle;
  settings.settle_max = settle_max;
  settings.probe_strain = positive("probe_strain", probe_strain);
  settings.probe_steps = probe_steps;
  if (probe) {
    settings.probe = dem::probe_kind_from(*probe, "probe");
    if (*settings.probe == dem::ProbeKind::both) {
      throw input_error("probe", "'both' (allowed: 'static', 'dynamic', None)");
    }
  } else {
    settings.probe.reset();
  }
  dem::Material material;
  material.shear_modulus = shear_modulus;
  material.poisson = poisson;
  material.friction = friction;
  material.validate();
  dem::lammps::ImportOptions import;
  import.units = units;
  if (!type_map.empty()) import.type_map = dem::lammps::parse_type_map(type_map, "type_map");
  settings.cancel = PythonSignals{};

  dem::ProbeReport report;
  report.input = path;
  try {
    const py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    dem::LoadedScene scene = dem::load_scene(path, material, import);
    report.notes = std::move(scene.notes);
    dem::Simulation& sim = scene.sim;
    const double p_loaded = dem::prepare_packing(sim, settings);
    report.n = sim.bodies.size();
    report.probe = dem::probe_packing(sim, p_loaded, settings);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } catch (const cancelled&) {
    if (PyErr_Occurred()) throw py::error_already_set();  // KeyboardInterrupt, as Python raised it
    throw;
  }
  return report;
}

const dem::StaticProbeResult* static_of(const dem::ProbeReport& r) {
  return r.probe.state.static_result ? &*r.probe.state.static_result : nullptr;
}

const char* const probe_doc =
    R"(Probes a packing as gapstiff-dem-probe does: loads it (a LAMMPS atom_style
sphere data file, plain or gzip, or a gapstiff checkpoint), re-equilibrates it at its mean
stress (or at sigma3, Pa), measures the state (N, e, phi_a, p, sigma3, contacts, Z, rattlers)
and probes its small-strain stiffness: probe='static' solves the contact network's stiffness
(K, G and the 6x6 tensor C; G the triaxial one of Eq. (7) at zero strain), probe='dynamic' runs
the strain-driven triaxial probe of Eq. (7) (G only), None measures the state only.

shear_modulus, poisson: the particles' M (Pa) and nu (data files; a checkpoint keeps its own).
friction: the contacts' friction during the probe. density_scale: mass scaling. type_map:
LAMMPS types to phases ('1:fine,2:coarse'; default by size). units: 'si' or 'cgs'.
probe_strain, probe_steps: the dynamic probe's axial strain and steps. settle, settle_max: the
re-equilibration before the probe and its steps at most.

The GIL is released while it runs; Ctrl-C raises KeyboardInterrupt within 20 ms of a DEM step
or a solver iteration. Nothing is written. Returns a Probe. Raises InputError for a file or an
argument it cannot use, RunError when the run fails.)";

}  // namespace

}  // namespace gapstiff::python

PYBIND11_MODULE(_dem, m) {
  using namespace gapstiff::python;
  using dem::ProbeReport;
  m.doc() = "gapstiff's DEM probe: the state and the small-strain stiffness of a packing.";
  import_errors();
  register_error_translation();

  py::class_<ProbeReport>(m, "Probe",
                          "A probed packing: its state and its stiffness; report and to_dict() "
                          "are gapstiff-dem-probe's table and --json.")
      .def_property_readonly(
          "input", [](const ProbeReport& r) { return r.input; }, "the packing's file")
      .def_property_readonly(
          "n", [](const ProbeReport& r) { return r.n; }, "bodies")
      .def_property_readonly(
          "e", [](const ProbeReport& r) { return r.probe.state.e; }, "void ratio")
      .def_property_readonly(
          "phi_a", [](const ProbeReport& r) { return r.probe.state.phi_a; },
          "coarse volume fraction (Eq. 1)")
      .def_property_readonly(
          "p", [](const ProbeReport& r) { return r.probe.state.p; }, "mean stress, Pa")
      .def_property_readonly(
          "sigma3", [](const ProbeReport& r) { return r.probe.state.sigma3; }, "lateral stress, Pa")
      .def_property_readonly(
          "Z", [](const ProbeReport& r) { return r.probe.state.contacts.cn_total; },
          "coordination number, all bodies")
      .def_property_readonly(
          "G",
          [](const ProbeReport& r) -> py::object {
            const auto& st = r.probe.state;
            if (st.static_result) return py::float_(st.static_result->G_triaxial);
            if (st.dynamic_result) return py::float_(st.G_dynamic());
            return py::none();
          },
          "the triaxial small-strain shear modulus, Pa (Eq. 7), None without a probe")
      .def_property_readonly(
          "K",
          [](const ProbeReport& r) -> py::object {
            const auto* s = static_of(r);
            return s ? py::object(py::float_(s->K_iso)) : py::none();
          },
          "the bulk modulus of C's isotropic projection, Pa (static probe only)")
      .def_property_readonly(
          "G_iso",
          [](const ProbeReport& r) -> py::object {
            const auto* s = static_of(r);
            return s ? py::object(py::float_(s->G_iso)) : py::none();
          },
          "the shear modulus of C's isotropic projection, Pa (static probe only)")
      .def_property_readonly(
          "C",
          [](const ProbeReport& r) -> py::object {
            const auto* s = static_of(r);
            if (!s) return py::none();
            py::array_t<double> a({6, 6});
            auto x = a.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < 6; ++i) {
              for (py::ssize_t j = 0; j < 6; ++j) x(i, j) = s->C(i, j);
            }
            return std::move(a);
          },
          "the 6x6 stiffness tensor, Pa, Voigt order 11 22 33 23 13 12, engineering shear "
          "strains (static probe only)")
      .def_property_readonly(
          "notes", [](const ProbeReport& r) { return r.notes; }, "what the reader noted")
      .def_property_readonly(
          "report", [](const ProbeReport& r) { return dem::probe_table(r); },
          "the table gapstiff-dem-probe prints")
      .def(
          "to_dict", [](const ProbeReport& r) { return to_python(dem::probe_json(r)); },
          "Everything as gapstiff-dem-probe --json writes it, as Python values.")
      .def("__str__", [](const ProbeReport& r) { return dem::probe_table(r); })
      .def("__repr__", [](const ProbeReport& r) {
        return "<gapstiff.dem.Probe of " + r.input + ": " + std::to_string(r.n) +
               " bodies, e = " + gapstiff::io::format_fixed(r.probe.state.e, 4) + ">";
      });

  m.def("probe", &probe, probe_doc, py::arg("path_or_checkpoint"), py::kw_only(),
        py::arg("probe") = "static", py::arg("shear_modulus") = 10e9, py::arg("poisson") = 0.15,
        py::arg("friction") = 0.30, py::arg("density_scale") = 1.0, py::arg("type_map") = "",
        py::arg("units") = "si", py::arg("sigma3") = py::none(), py::arg("probe_strain") = 1e-5,
        py::arg("probe_steps") = 4000, py::arg("settle") = true, py::arg("settle_max") = 200000);
}

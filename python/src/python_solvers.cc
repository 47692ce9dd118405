// Minimal solvers written in Python inside the library's LO-RANSAC: `register_solver(name, fn)`
// adds an entry to the EssentialSolvers() registry (so the name works wherever a solver name
// does: estimate_relative_pose, pose, studies run from Python, solvers.five_point), and
// `estimate_relative_pose(..., solver=fn)` runs a function for one call. The robust loop runs
// without the GIL; each call of the function takes it, builds the sample's arrays, calls the
// function and converts its matrices back.
#include <cmath>
#include <map>

#include "bindings.h"
#include "geometry/pose/fit_two_view_model.h"
#include "geometry/solvers/essential_solver.h"

namespace twoview::python {
namespace {

// The functions of the names registered from Python (read and written with the GIL held).
// Never destroyed: the registry entries may outlive the interpreter's objects at exit.
struct PythonSolver {
  py::object* fn;
  int sample_size;
};
std::map<std::string, PythonSolver>& PythonSolvers() {
  static auto* solvers = new std::map<std::string, PythonSolver>();
  return *solvers;
}

std::string TypeName(const py::handle& obj) { return py::str(py::type::of(obj).attr("__name__")); }

// One 3 x 3 matrix of the function's answer.
Eigen::Matrix3d CandidateOf(const py::handle& item, const std::string& what, size_t index) {
  const std::string where = what + ": candidate " + std::to_string(index);
  py::array a;
  try {
    a = py::array::ensure(item);
  } catch (const py::error_already_set&) {
  }
  if (!a || (a.dtype().kind() != 'f' && a.dtype().kind() != 'i' && a.dtype().kind() != 'u'))
    throw py::type_error(where + ": expected a 3 x 3 array of numbers, got " + TypeName(item));
  if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i)
      shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(where + ": expected shape (3, 3), got (" + shape + ")");
  }
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  Eigen::Matrix3d E;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      E(r, c) = d.data()[3 * r + c];
      if (!std::isfinite(E(r, c))) throw py::value_error(where + ": non-finite entry");
    }
  return E;
}

// The function's answer: a list (or tuple) of 3 x 3 arrays, or one K x 3 x 3 array.
int AppendCandidates(const py::handle& out, const std::string& what,
                     std::vector<Eigen::Matrix3d>* Es, const std::string& kind = "essential") {
  const std::string expected = "expected a list of 3 x 3 " + kind + " matrices (empty for none)";
  if (py::isinstance<py::array>(out)) {
    const py::array a = py::reinterpret_borrow<py::array>(out);
    if (a.ndim() != 3 || a.shape(1) != 3 || a.shape(2) != 3)
      throw py::value_error(what + ": " + expected +
                            " or a K x 3 x 3 array, got an array of shape " +
                            std::string(py::str(out.attr("shape"))));
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
      Es->push_back(CandidateOf(out[py::int_(i)], what, static_cast<size_t>(i)));
    return static_cast<int>(a.shape(0));
  }
  if (!py::isinstance<py::list>(out) && !py::isinstance<py::tuple>(out))
    throw py::type_error(what + ": " + expected + ", got " + TypeName(out));
  size_t i = 0;
  for (const py::handle item : out) Es->push_back(CandidateOf(item, what, i++));
  return static_cast<int>(i);
}

// fn(a, b) with the GIL held: a Python exception of `fn` propagates as itself, with a note
// naming the solver (`what`).
py::object CallSolverFn(PyObject* fn, const std::string& what, const py::array& a,
                        const py::array& b) {
  try {
    return py::reinterpret_borrow<py::object>(fn)(a, b);
  } catch (py::error_already_set& e) {
    if (py::hasattr(e.value(), "add_note"))
      e.value().attr("add_note")("raised by the Python " + what + " inside LO-RANSAC");
    (void)e.what();  // its text is made now, with the GIL
    throw;
  }
}

// Calls `fn(f0, f1)` on the sample (two k x 3 float64 arrays of unit bearing vectors) with
// the GIL, appending its candidates. A Python exception of `fn` propagates as itself (a note
// names the solver); a wrong answer is a TypeError / ValueError naming the solver.
int CallPython(PyObject* fn, const std::string& name, const opengv::bearingVectors_t& f0,
               const opengv::bearingVectors_t& f1, const std::vector<int>& idx,
               std::vector<Eigen::Matrix3d>* Es) {
  py::gil_scoped_acquire gil;
  const py::ssize_t k = static_cast<py::ssize_t>(idx.size());
  py::array_t<double> a({k, py::ssize_t{3}}), b({k, py::ssize_t{3}});
  double *pa = a.mutable_data(), *pb = b.mutable_data();
  for (py::ssize_t i = 0; i < k; ++i)
    for (int c = 0; c < 3; ++c) {
      pa[3 * i + c] = f0[idx[i]][c];
      pb[3 * i + c] = f1[idx[i]][c];
    }
  const std::string what = "solver '" + name + "'";
  return AppendCandidates(CallSolverFn(fn, what, a, b), what, Es);
}

// Calls `fn(x0n, x1n)` on the sample (two k x 2 float64 arrays of normalized points) with the
// GIL, appending its candidate F's or H's; errors as CallPython's.
void CallPythonModel(PyObject* fn, const std::string& name, const std::string& kind,
                     const std::vector<Eigen::Vector2d>& x0n,
                     const std::vector<Eigen::Vector2d>& x1n, std::vector<Eigen::Matrix3d>* out) {
  py::gil_scoped_acquire gil;
  const py::ssize_t k = static_cast<py::ssize_t>(x0n.size());
  py::array_t<double> a({k, py::ssize_t{2}}), b({k, py::ssize_t{2}});
  double *pa = a.mutable_data(), *pb = b.mutable_data();
  for (py::ssize_t i = 0; i < k; ++i)
    for (int c = 0; c < 2; ++c) {
      pa[2 * i + c] = x0n[i][c];
      pb[2 * i + c] = x1n[i][c];
    }
  const std::string what = "solver '" + name + "'";
  AppendCandidates(CallSolverFn(fn, what, a, b), what, out, kind);
}

// The functions registered for F and H (model -> name -> function), as PythonSolvers().
std::map<std::string, PythonSolver>& PythonModelSolvers(const std::string& model) {
  static auto* solvers = new std::map<std::string, std::map<std::string, PythonSolver>>();
  return (*solvers)[model];
}

int MinimalSample(const std::string& model) {
  return ModelSampleSize(TwoViewModelFromString(model), nullptr);
}
const char* KindOf(const std::string& model) { return model == "F" ? "fundamental" : "homography"; }

// A solver name as specs and option values can hold it.
void CheckName(const std::string& name) {
  if (name.empty()) ThrowValue("name: must not be empty");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      ThrowValue("name: '" + name + "' may hold letters, digits, '-', '_' and '.' only");
}

int SampleSizeArg(const py::handle& value, const std::string& name, int min = 5) {
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))
    ThrowValue(name + ": must be an integer, got " + std::string(py::repr(value)));
  const long n = value.cast<long>();
  if (n < min || n > 64)
    ThrowValue(name + ": must be " + std::to_string(min) + " to 64 (matches per sample), got " +
               std::to_string(n));
  return static_cast<int>(n);
}

// register_solver(..., model="F"|"H"): a name find_fundamental / find_homography take.
void RegisterModelSolver(const std::string& name, const py::object& fn, const py::object& size_arg,
                         const std::string& model) {
  auto& solvers = PythonModelSolvers(model);
  const int size = size_arg.is_none()
                       ? MinimalSample(model)
                       : SampleSizeArg(size_arg, "sample_size", MinimalSample(model));
  const auto known = solvers.find(name);
  if (known != solvers.end()) {
    if (known->second.sample_size != size)
      ThrowValue("sample_size: '" + name + "' was registered with " +
                 std::to_string(known->second.sample_size) + "; a registered name keeps it");
    *known->second.fn = fn;
    return;
  }
  solvers[name] = {new py::object(fn), size};
}

void RegisterSolverFn(const std::string& name, const py::object& fn, const py::object& sample_size,
                      const std::string& model, const std::string& help) {
  CheckName(name);
  if (!PyCallable_Check(fn.ptr())) ThrowType("fn: expected a callable, got " + TypeName(fn));
  if (model == "F" || model == "H") return RegisterModelSolver(name, fn, sample_size, model);
  if (model != "E") ThrowValue("model: must be E, F or H, got '" + model + "'");
  const int size = SampleSizeArg(sample_size.is_none() ? py::int_(5) : sample_size, "sample_size");
  auto& solvers = PythonSolvers();
  const auto known = solvers.find(name);
  if (known != solvers.end()) {  // a new function for a name registered from Python
    if (known->second.sample_size != size)
      ThrowValue("sample_size: '" + name + "' was registered with " +
                 std::to_string(known->second.sample_size) + "; a registered name keeps it");
    *known->second.fn = fn;
    return;
  }
  if (EssentialSolvers().Find(name))
    ThrowValue("name: '" + name + "' is a solver of the library (" + EssentialSolvers().Known() +
               "); choose another name");
  solvers[name] = {new py::object(fn), size};
  const std::string text =
      help.empty() ? "a Python function (" + std::string(py::str(py::repr(fn))) + ")" : help;
  EssentialSolvers().Add(EssentialSolverEntry{
      name, text, size,
      [name](const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
             const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es) {
        py::gil_scoped_acquire gil;  // held through the call (a new registration may replace fn)
        const py::object fn = *PythonSolvers().at(name).fn;
        return CallPython(fn.ptr(), name, f0, f1, idx, Es);
      }});
}

}  // namespace

std::optional<EssentialSolverEntry> CallableSolver(const py::handle& solver) {
  if (py::isinstance<py::str>(solver) || !PyCallable_Check(solver.ptr())) return std::nullopt;
  const int size = py::hasattr(solver, "sample_size")
                       ? SampleSizeArg(solver.attr("sample_size"), "solver.sample_size")
                       : 5;
  std::string name = "python";
  if (py::hasattr(solver, "__name__")) name += ":" + std::string(py::str(solver.attr("__name__")));
  PyObject* fn = solver.ptr();  // kept alive by the caller's arguments during the call
  return EssentialSolverEntry{
      name, "a Python function", size,
      [fn, name](const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                 const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es) {
        return CallPython(fn, name, f0, f1, idx, Es);
      }};
}

ModelSolverEntry ModelSolverArg(const py::handle& solver, const std::string& model) {
  const std::string kind = KindOf(model);
  if (py::isinstance<py::str>(solver)) {
    const std::string name = py::cast<std::string>(solver);
    auto& solvers = PythonModelSolvers(model);
    if (!solvers.count(name)) {
      std::string known;
      for (const auto& [n, s] : solvers) known += (known.empty() ? "" : ", ") + n;
      ThrowValue("solver: no " + kind + " solver '" + name +
                 "' registered (register_solver(..., "
                 "model='" +
                 model + "'))" + (known.empty() ? "" : "; registered: " + known));
    }
    return ModelSolverEntry{name, solvers.at(name).sample_size,
                            [name, model, kind](const std::vector<Eigen::Vector2d>& x0n,
                                                const std::vector<Eigen::Vector2d>& x1n,
                                                std::vector<Eigen::Matrix3d>* out) {
                              py::gil_scoped_acquire gil;
                              const py::object fn = *PythonModelSolvers(model).at(name).fn;
                              CallPythonModel(fn.ptr(), name, kind, x0n, x1n, out);
                            }};
  }
  if (!PyCallable_Check(solver.ptr()))
    ThrowType("solver: expected a callable or a registered name, got " + TypeName(solver));
  const int size =
      py::hasattr(solver, "sample_size")
          ? SampleSizeArg(solver.attr("sample_size"), "solver.sample_size", MinimalSample(model))
          : MinimalSample(model);
  std::string name = "python";
  if (py::hasattr(solver, "__name__")) name += ":" + std::string(py::str(solver.attr("__name__")));
  PyObject* fn = solver.ptr();  // kept alive by the caller's arguments during the call
  return ModelSolverEntry{
      name, size,
      [fn, name, kind](const std::vector<Eigen::Vector2d>& x0n,
                       const std::vector<Eigen::Vector2d>& x1n, std::vector<Eigen::Matrix3d>* out) {
        CallPythonModel(fn, name, kind, x0n, x1n, out);
      }};
}

void RegisterPythonSolvers(py::module_& m) {
  m.def("register_solver", &RegisterSolverFn, py::arg("name"), py::arg("fn"),
        py::arg("sample_size") = py::none(), py::arg("model") = "E", py::arg("help") = "",
        "register_solver(name, fn, sample_size=None, model='E', help='') -> None\n\n"
        "Adds a minimal solver written in Python to the library's solvers, so that `name` works\n"
        "wherever a solver name does (estimate_relative_pose, pose, studies run from Python,\n"
        "solvers.five_point). fn(f0, f1) gets the sample: two sample_size x 3 float64 arrays of\n"
        "unit bearing vectors (rows match; f1^T E f0 = 0), and returns a list of candidate 3 x 3\n"
        "essential matrices (any scale; an empty list when it finds none) or one K x 3 x 3 "
        "array.\n"
        "It runs inside LO-RANSAC, which takes the GIL for each call only. An exception of fn\n"
        "propagates as itself (with a note naming the solver). Registering a name again "
        "replaces\n"
        "its function (with the same sample_size); a library solver's name cannot be taken.\n"
        "Register solvers before estimates run in other threads.\n"
        "model='F' or 'H': a minimal solver of the fundamental matrix or the homography for\n"
        "find_fundamental / find_homography(..., solver=name): fn(x0n, x1n) gets two\n"
        "sample_size x 2 arrays of normalized points (K^-1 applied; sample_size default 7 for F,\n"
        "4 for H) and returns candidate F's (x1n^T F x0n = 0) or H's (x1n ~ H x0n).");
}

}  // namespace twoview::python

// twoview.solvers: the minimal solvers on their own, for people who test solvers. The
// essential-matrix solvers are the EssentialSolvers() registry (a new entry appears here with
// no binding code); seven- and eight-point F, the weighted eight-point E, the homography DLT and
// the rotation-only fit are the library's free functions.
#include <cmath>
#include <limits>

#include "bindings.h"
#include "geometry/core/normalized_matches.h"
#include "geometry/pose/pose_from_essential.h"
#include "geometry/pose/relative_pose_options.h"
#include "geometry/solvers/eight_point.h"
#include "geometry/solvers/eight_point_fundamental.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/solvers/homography_dlt.h"
#include "geometry/solvers/rotation_only.h"
#include "geometry/solvers/seven_point.h"
#include "geometry/synthetic/minimal_problems.h"

namespace twoview::python {
namespace {

// Bearing vectors (N x 3), normalized to unit length; zero rows are a ValueError. Rows of unit
// length to rounding (as the robust loop hands a Python solver its sample) are kept as they
// are, so that a solver called from Python sees the very numbers it sees inside the loop.
opengv::bearingVectors_t Bearings(const py::object& obj, const std::string& name) {
  const Vec3List v = Points3(obj, name);
  opengv::bearingVectors_t out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (!(v[i].norm() > 0)) ThrowValue(name + ": row " + std::to_string(i) + " is the zero vector");
    const bool unit =
        std::abs(v[i].squaredNorm() - 1.0) <= 4 * std::numeric_limits<double>::epsilon();
    out[i] = unit ? v[i] : v[i].normalized();
  }
  return out;
}

py::list MatrixList(const std::vector<Eigen::Matrix3d>& Ms) {
  py::list out;
  for (const Eigen::Matrix3d& M : Ms) out.append(ToArray(Eigen::MatrixXd(M)));
  return out;
}

std::vector<int> Iota(size_t n) {
  std::vector<int> idx(n);
  for (size_t i = 0; i < n; ++i) idx[i] = static_cast<int>(i);
  return idx;
}

void RequireCount(size_t n, size_t need, bool at_least, const std::string& what) {
  if (at_least ? n < need : n != need)
    ThrowValue(what + ": needs " + (at_least ? "at least " : "exactly ") + std::to_string(need) +
               " correspondences, got " + std::to_string(n));
}

py::list EssentialFn(const py::object& f0, const py::object& f1, const std::string& solver) {
  const EssentialSolverEntry& e = EssentialSolvers().Get(solver, "solver");
  const opengv::bearingVectors_t b0 = Bearings(f0, "f0"), b1 = Bearings(f1, "f1");
  if (b0.size() != b1.size()) ThrowValue("f0, f1: must hold the same number of bearing vectors");
  // A minimal solver gets exactly its sample; a non-minimal one (eight-point) any larger set.
  RequireCount(b0.size(), static_cast<size_t>(e.sample_size), e.sample_size >= 8,
               "solver '" + solver + "'");
  std::vector<Eigen::Matrix3d> Es;
  {
    py::gil_scoped_release release;
    e.solve(b0, b1, Iota(b0.size()), &Es);
  }
  return MatrixList(Es);
}

std::pair<Vec2List, Vec2List> Pair(const py::object& x0, const py::object& x1) {
  Vec2List a = Points2(x0, "x0"), b = Points2(x1, "x1");
  if (a.size() != b.size()) ThrowValue("x0, x1: must hold the same number of points");
  return {std::move(a), std::move(b)};
}

py::list SevenPointFn(const py::object& x0, const py::object& x1) {
  const auto [a, b] = Pair(x0, x1);
  RequireCount(a.size(), 7, false, "seven_point");
  std::vector<Eigen::Matrix3d> Fs;
  SevenPointFundamental(a.data(), b.data(), &Fs);
  return MatrixList(Fs);
}

py::object EightPointFn(const py::object& x0, const py::object& x1, const py::object& weights) {
  const auto [a, b] = Pair(x0, x1);
  RequireCount(a.size(), 8, true, "eight_point");
  const std::vector<double> w =
      weights.is_none() ? std::vector<double>{} : Vector(weights, "weights", a.size());
  Eigen::Matrix3d F;
  bool ok;
  {
    py::gil_scoped_release release;
    ok = EightPointFundamental(a, b, w, &F);
  }
  return ok ? py::object(ToArray(Eigen::MatrixXd(F))) : py::none();
}

py::object EssentialEightPointFn(const py::object& x0n, const py::object& x1n,
                                 const py::object& weights) {
  const auto [a, b] = Pair(x0n, x1n);
  RequireCount(a.size(), 8, true, "essential_eight_point");
  const std::vector<double> w =
      weights.is_none() ? std::vector<double>{} : Vector(weights, "weights", a.size());
  Eigen::Matrix3d E;
  const bool ok = EightPointWeighted(a, b, Iota(a.size()), w, &E);
  return ok ? py::object(ToArray(Eigen::MatrixXd(E))) : py::none();
}

// Normalized points as matches of two identity cameras (the solvers' native input).
NormalizedMatches Normalized(const py::object& x0n, const py::object& x1n) {
  auto [a, b] = Pair(x0n, x1n);
  NormalizedMatches m;
  m.x0 = std::move(a);
  m.x1 = std::move(b);
  return m;
}

py::object HomographyFn(const py::object& x0n, const py::object& x1n) {
  const NormalizedMatches m = Normalized(x0n, x1n);
  RequireCount(m.size(), 4, true, "homography");
  Eigen::Matrix3d H;
  return FitHomography(m, Iota(m.size()), &H) ? py::object(ToArray(Eigen::MatrixXd(H)))
                                              : py::none();
}

py::object RotationFn(const py::object& x0n, const py::object& x1n) {
  const NormalizedMatches m = Normalized(x0n, x1n);
  RequireCount(m.size(), 2, true, "rotation");
  const Eigen::Matrix3d R = FitRotationOnly(m, Iota(m.size()));
  return R.allFinite() ? py::object(ToArray(Eigen::MatrixXd(R))) : py::none();
}

py::object PoseFromEssentialFn(const py::object& E, const py::object& x0n, const py::object& x1n) {
  const Eigen::Matrix3d e = Matrix3(E, "E");
  const NormalizedMatches m = Normalized(x0n, x1n);
  int in_front = 0;
  const RelativePose p = PoseFromEssential(e, m.x0, m.x1, Iota(m.size()), &in_front);
  return py::make_tuple(PoseObject(p), in_front);
}

MinimalProblemType ProblemType(const std::string& name) {
  std::string known;
  for (const MinimalProblemType t : kAllMinimalProblemTypes) {
    if (name == ToString(t)) return t;
    known += (known.empty() ? "" : ", ") + std::string(ToString(t));
  }
  ThrowValue("problem: must be one of " + known + ", got '" + name + "'");
}

py::object MinimalProblemFn(const std::string& type, int num_points, uint64_t seed) {
  const MinimalProblemType t = ProblemType(type);
  if (num_points < 1)
    ThrowValue("num_points: must be at least 1, got " + std::to_string(num_points));
  std::mt19937_64 rng(seed);
  const MinimalProblem p = MakeMinimalProblem(t, num_points, &rng);
  py::dict d;
  d["pose"] = PoseObject(p.cam1_from_cam0);
  d["camera0"] = p.camera0;
  d["camera1"] = p.camera1;
  d["E"] = ToArray(Eigen::MatrixXd(p.E));
  d["F"] = ToArray(Eigen::MatrixXd(p.F));
  d["f0"] = ToArray(p.f0);
  d["f1"] = ToArray(p.f1);
  d["x0"] = ToArray(p.x0);
  d["x1"] = ToArray(p.x1);
  return MakeRecord("MinimalProblem", d);
}

}  // namespace

void RegisterSolvers(py::module_& parent) {
  py::module_ m =
      parent.def_submodule("solvers", "Minimal solvers on bearing vectors and normalized points.");
  m.def(
      "names", [] { return EssentialSolvers().Names(); },
      "Names of the registered essential-matrix solvers.");
  m.def(
      "info",
      [] {
        py::list out;
        for (const EssentialSolverEntry& e : EssentialSolvers().entries()) {
          py::dict d;
          d["name"] = e.name;
          d["help"] = e.help;
          d["sample_size"] = e.sample_size;
          out.append(MakeRecord("Solver", d));
        }
        return out;
      },
      "The registered essential-matrix solvers: name, help, sample_size.");
  m.def(
      "five_point", &EssentialFn, py::arg("f0"), py::arg("f1"),
      py::arg("solver") = RelativePoseOptions().solver,
      "five_point(f0, f1, solver='nister-sturm') -> list of 3 x 3 E\n\n"
      "The candidate essential matrices (f1^T E f0 = 0, E = [t]x R of cam1_from_cam0, unit "
      "Frobenius\n"
      "norm) of bearing vectors f0, f1 (N x 3; normalized here). `solver` is any name of names();\n"
      "a minimal solver takes exactly its sample size (5), 'eight-point' 8 or more.");
  m.def("essential", &EssentialFn, py::arg("f0"), py::arg("f1"),
        py::arg("solver") = RelativePoseOptions().solver,
        "Same as five_point (any registered solver, e.g. 'eight-point').");
  m.def("seven_point", &SevenPointFn, py::arg("x0"), py::arg("x1"),
        "seven_point(x0, x1) -> list of 3 x 3 F (x1^T F x0 = 0) of 7 correspondences (pixels or\n"
        "normalized); up to 3 real solutions.");
  m.def("eight_point", &EightPointFn, py::arg("x0"), py::arg("x1"), py::arg("weights") = py::none(),
        "eight_point(x0, x1, weights=None) -> 3 x 3 F or None: normalized (optionally weighted) "
        "eight-point\n"
        "fundamental matrix of N >= 8 correspondences, rank 2, unit Frobenius norm.");
  m.def("essential_eight_point", &EssentialEightPointFn, py::arg("x0n"), py::arg("x1n"),
        py::arg("weights") = py::none(),
        "Weighted eight-point E on normalized points (z = 1), projected onto the essential "
        "manifold; None\n"
        "when degenerate.");
  m.def("homography", &HomographyFn, py::arg("x0n"), py::arg("x1n"),
        "Least-squares DLT homography x1n ~ H x0n of N >= 4 normalized points; None when "
        "degenerate.");
  m.def("rotation", &RotationFn, py::arg("x0n"), py::arg("x1n"),
        "Least-squares rotation x1n ~ R x0n (pure rotation) of N >= 2 normalized points.");
  m.def(
      "problem_types",
      [] {
        std::vector<std::string> names;
        for (const MinimalProblemType t : kAllMinimalProblemTypes) names.push_back(ToString(t));
        return names;
      },
      "Names of the minimal problem types of minimal_problem().");
  m.def("minimal_problem", &MinimalProblemFn, py::arg("problem") = "general",
        py::arg("num_points") = 5, py::arg("seed") = 0,
        "minimal_problem(problem='general', num_points=5, seed=0) -> Record\n\n"
        "A random problem for the solvers (the generator of the C++ solver tests and benchmarks):\n"
        "pose, camera0/1, the true E and F (unit Frobenius norm), bearings f0, f1 and pixels x0, "
        "x1.\n"
        "problem: one of problem_types() (general, near_planar, small_baseline, forward, ...).");
  m.def(
      "distance_up_to_scale",
      [](const py::object& A, const py::object& B) {
        return DistanceUpToScale(Matrix3(A, "A"), Matrix3(B, "B"));
      },
      py::arg("A"), py::arg("B"),
      "min over the sign of ||A/|A| -/+ B/|B|||_F: how far two E's or F's differ.");
  m.def("pose_from_essential", &PoseFromEssentialFn, py::arg("E"), py::arg("x0n"), py::arg("x1n"),
        "pose_from_essential(E, x0n, x1n) -> (Pose, num_in_front): the decomposition of E with the "
        "most\n"
        "normalized points in front of both cameras.");
}

}  // namespace twoview::python

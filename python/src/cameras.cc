// twoview.Camera (every COLMAP camera model of geometry/core/camera_models.h) and
// twoview.Pose (cam1_from_cam0: X1 = R X0 + t).
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "bindings.h"
#include "experiments/io/pose_json.h"
#include "geometry/core/camera_io.h"

namespace twoview::python {
namespace {

// Parameters in COLMAP's order with OpenCV's pixel centres (the library's convention).
std::vector<double> Params(const Camera& c) {
  std::vector<double> p;
  p.push_back(c.fx);
  if (c.Info().num_focal == 2) p.push_back(c.fy);
  p.push_back(c.cx);
  p.push_back(c.cy);
  p.insert(p.end(), c.distortion.begin(), c.distortion.end());
  return p;
}

Camera MakeCamera(const std::string& model_name, int width, int height,
                  const std::vector<double>& p) {
  const CameraModel model = CameraModelFromName(model_name, "model");
  const CameraModelInfo& info = ModelInfo(model);
  if (static_cast<int>(p.size()) != info.num_params())
    ThrowValue("params: " + std::string(info.name) + " takes " + std::to_string(info.num_params()) +
               " parameters (" + info.params + "), got " + std::to_string(p.size()));
  if (width < 0 || height < 0) ThrowValue("width, height: must be >= 0 (0 = unknown)");
  const int f = info.num_focal;
  Camera c(model, p[0], f == 2 ? p[1] : p[0], p[f], p[f + 1], width, height,
           std::vector<double>(p.begin() + f + 2, p.end()));
  c.Validate("camera");
  return c;
}

Camera FromK(const Eigen::Matrix3d& K, int width, int height, const std::string& name) {
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || std::abs(K(2, 2) - 1.0) > 1e-12)
    ThrowValue(name + ": K must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  if (K(0, 1) != 0)
    ThrowValue(name + ": K has a skew (K[0, 1] != 0), which no camera model here has");
  Camera c(K(0, 0), K(1, 1), K(0, 2), K(1, 2), width, height);
  c.Validate(name);
  return c;
}

// Applies f to each row; NaN rows stay NaN.
template <class In, class Out, class F>
std::vector<Out> Map(const std::vector<In>& in, F f) {
  std::vector<Out> out(in.size());
  for (size_t i = 0; i < in.size(); ++i) out[i] = f(in[i]);
  return out;
}

std::string Num(double v) { return ShortestNumber(v); }

std::string CameraRepr(const Camera& c) {
  std::string s = std::string("Camera('") + c.Info().name + "', " + std::to_string(c.width) + ", " +
                  std::to_string(c.height) + ", [";
  const std::vector<double> p = Params(c);
  for (size_t i = 0; i < p.size(); ++i) s += (i ? ", " : "") + Num(p[i]);
  return s + "])";
}

bool Equal(const Camera& a, const Camera& b) {
  return a.model == b.model && a.width == b.width && a.height == b.height && Params(a) == Params(b);
}

void CheckRotation(const Eigen::Matrix3d& R, const std::string& name) {
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (err > 1e-5 || R.determinant() < 0)
    ThrowValue(name + ": not a rotation matrix (|R^T R - I| = " + Num(err) +
               ", det = " + Num(R.determinant()) + ")");
}

RelativePose MakePose(const py::object& R, const py::object& t) {
  RelativePose p;
  p.R = R.is_none() ? Eigen::Matrix3d::Identity() : Matrix3(R, "R");
  p.t = t.is_none() ? Eigen::Vector3d::Zero()
                    : Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(Vector(t, "t", 3).data()));
  CheckRotation(p.R, "R");
  return p;
}

Eigen::Matrix4d PoseMatrix(const RelativePose& p) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = p.R;
  T.topRightCorner<3, 1>() = p.t;
  return T;
}

RelativePose FromMatrix(const py::handle& obj, const std::string& name) {
  const py::array a = py::array::ensure(obj);
  const int rows = a && a.ndim() == 2 && a.shape(0) == 3 ? 3 : 4;
  const Eigen::MatrixXd T = Matrix(obj, name, rows, 4);
  if (rows == 4 && (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    ThrowValue(name + ": the last row of a 4 x 4 pose must be [0, 0, 0, 1]");
  RelativePose p;
  p.R = T.topLeftCorner<3, 3>();
  p.t = T.topRightCorner<3, 1>();
  CheckRotation(p.R, name);
  return p;
}

double AngleDeg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

std::string PoseRepr(const RelativePose& p) {
  std::ostringstream s;
  s.precision(6);
  const Eigen::Quaterniond q(p.R);
  s << "Pose(rotation=" << AngleDeg(p.R) << " deg, q_wxyz=[" << q.w() << ", " << q.x() << ", "
    << q.y() << ", " << q.z() << "], t=[" << p.t.x() << ", " << p.t.y() << ", " << p.t.z() << "])";
  return s.str();
}

// One chained definition per bound member (long, but splitting it would scatter the class).
// One pybind11 chain of `.def`s per class: a list of bindings, long but flat.
void RegisterCamera(py::module_& m) {
  py::class_<Camera>(
      m, "Camera",
      "A camera: pinhole intrinsics plus one of COLMAP's lens models (camera_models()).\n\n"
      "Camera(model, width, height, params): params in COLMAP's order for the model\n"
      "(OPENCV: fx, fy, cx, cy, k1, k2, p1, p2) with OpenCV's pixel centres (the top-left\n"
      "pixel's centre is (0, 0); COLMAP's lines and files use (0.5, 0.5): see from_colmap).\n"
      "Wherever a camera is expected, a 3 x 3 K matrix is accepted as a PINHOLE camera.")
      .def(py::init([](const std::string& model, int width, int height, const py::object& params) {
             return MakeCamera(model, width, height, Vector(params, "params"));
           }),
           py::arg("model"), py::arg("width"), py::arg("height"), py::arg("params"))
      .def_static(
          "from_K",
          [](const py::object& K, int width, int height) {
            return FromK(Matrix3(K, "K"), width, height, "K");
          },
          py::arg("K"), py::arg("width") = 0, py::arg("height") = 0,
          "A PINHOLE camera from a 3 x 3 K (no skew).")
      .def_static(
          "from_colmap",
          [](const std::string& line) { return ParseColmapCameraLine(line, "from_colmap"); },
          py::arg("line"),
          "From COLMAP's line form 'MODEL WIDTH HEIGHT PARAMS...' (an optional leading camera id "
          "is\n"
          "ignored), in COLMAP's pixel convention (converted).")
      .def_static(
          "from_string",
          [](const std::string& text) { return Camera::FromString(text, "from_string"); },
          py::arg("text"), "From 'fx,fy,cx,cy' (the CLI's --intrinsics) or a COLMAP line.")
      .def_static(
          "read", [](const py::object& path) { return ReadCameraFile(PathArg(path, "path")); },
          py::arg("path"),
          "A camera file: a K matrix (9 numbers), 'fx,fy,cx,cy', or one COLMAP camera line.")
      .def_static(
          "read_colmap_cameras",
          [](const py::object& path) { return ReadColmapCameras(PathArg(path, "path")); },
          py::arg("path"), "COLMAP's cameras.txt: {camera_id: Camera}.")
      .def_static(
          "write_colmap_cameras",
          [](const py::object& path, const std::map<int, Camera>& cameras) {
            WriteColmapCameras(PathArg(path, "path"), cameras);
          },
          py::arg("path"), py::arg("cameras"),
          "Writes {camera_id: Camera} as COLMAP's cameras.txt.")
      .def_property_readonly("model", [](const Camera& c) { return std::string(c.Info().name); })
      .def_readonly("width", &Camera::width)
      .def_readonly("height", &Camera::height)
      .def_readonly("fx", &Camera::fx)
      .def_readonly("fy", &Camera::fy)
      .def_readonly("cx", &Camera::cx)
      .def_readonly("cy", &Camera::cy)
      .def_property_readonly(
          "params", [](const Camera& c) { return ToArray(Params(c)); },
          "COLMAP's parameter list of the model, OpenCV pixel centres.")
      .def_property_readonly("param_names",
                             [](const Camera& c) {
                               std::vector<std::string> names;
                               for (int i = 0; i < c.Info().num_params(); ++i)
                                 names.push_back(ParamName(c.Info(), i));
                               return names;
                             })
      .def_property_readonly(
          "colmap_params", [](const Camera& c) { return ToArray(c.ColmapParams()); },
          "COLMAP's parameter list in COLMAP's pixel convention (cx + 0.5, cy + 0.5).")
      .def_property_readonly("distortion", [](const Camera& c) { return ToArray(c.distortion); })
      .def_property_readonly(
          "K", [](const Camera& c) { return ToArray(Eigen::MatrixXd(c.K())); },
          "3 x 3 K of the pinhole part (the undistorted image's K).")
      .def_property_readonly("has_distortion", &Camera::HasDistortion)
      .def_property_readonly("mean_focal", &Camera::MeanFocal)
      .def(
          "project",
          [](const Camera& c, const py::object& X) {
            const Vec3List p = Points3(X, "X");
            return ToArray(Map<Eigen::Vector3d, Eigen::Vector2d>(
                p, [&](const Eigen::Vector3d& x) { return c.Project(x); }));
          },
          py::arg("X"), "Pixels (N x 2) of points X (N x 3) in camera coordinates.")
      .def(
          "unproject",
          [](const Camera& c, const py::object& px) {
            const Vec2List p = Points2(px, "px");
            return ToArray(Map<Eigen::Vector2d, Eigen::Vector3d>(
                p, [&](const Eigen::Vector2d& x) { return c.PixelToBearing(x); }));
          },
          py::arg("px"),
          "Unit bearing vectors (N x 3) of pixels (N x 2); NaN rows where a pixel has no ray.")
      .def(
          "pixel_to_normalized",
          [](const Camera& c, const py::object& px) {
            const Vec2List p = Points2(px, "px");
            return ToArray(Map<Eigen::Vector2d, Eigen::Vector2d>(
                p, [&](const Eigen::Vector2d& x) { return c.PixelToNormalized(x); }));
          },
          py::arg("px"),
          "Undistorted points of the plane z = 1 (N x 2); NaN rows where there is none.")
      .def(
          "normalized_to_pixel",
          [](const Camera& c, const py::object& xn) {
            const Vec2List p = Points2(xn, "xn");
            return ToArray(Map<Eigen::Vector2d, Eigen::Vector2d>(
                p, [&](const Eigen::Vector2d& x) { return c.NormalizedToPixel(x); }));
          },
          py::arg("xn"),
          "Pixels (N x 2) of points of the plane z = 1 (distorted by the lens model).")
      .def("scaled", &Camera::Scaled, py::arg("s"),
           "The camera of the image resized by s (pixel centres kept).")
      .def("undistorted", &Camera::Undistorted,
           "The PINHOLE camera of the undistorted image (same K and size).")
      .def("to_colmap_line", &Camera::ToColmapLine,
           "COLMAP's line form (COLMAP's pixel convention), exact.")
      .def(
          "validate", [](const Camera& c) { c.Validate("camera"); },
          "Raises ValueError when the camera is invalid.")
      .def(
          "__array__",
          [](const Camera& c, const py::object& dtype, const py::object&) {
            py::object K = ToArray(Eigen::MatrixXd(c.K()));
            return dtype.is_none() ? K : K.attr("astype")(dtype);
          },
          py::arg("dtype") = py::none(), py::arg("copy") = py::none(),
          "numpy.asarray(camera) is its K (a new array).")
      .def("__repr__", &CameraRepr)
      .def("__eq__",
           [](const Camera& a, const py::object& b) {
             return py::isinstance<Camera>(b) && Equal(a, b.cast<Camera>());
           })
      .def("__hash__", [](const Camera& c) { return py::hash(py::str(CameraRepr(c))); })
      .def(py::pickle(
          [](const Camera& c) {
            return py::make_tuple(std::string(c.Info().name), c.width, c.height, Params(c));
          },
          [](const py::tuple& t) {
            if (t.size() != 4) throw std::runtime_error("Camera: bad pickle state");
            return MakeCamera(t[0].cast<std::string>(), t[1].cast<int>(), t[2].cast<int>(),
                              t[3].cast<std::vector<double>>());
          }));

  m.def(
      "camera_models",
      [] {
        py::list out;
        for (const CameraModelInfo& i : SupportedCameraModels()) {
          py::dict d;
          d["name"] = i.name;
          d["id"] = static_cast<int>(i.model);
          d["params"] = i.params;
          d["num_params"] = i.num_params();
          d["fisheye"] = i.fisheye;
          out.append(MakeRecord("CameraModel", d));
        }
        return out;
      },
      "The camera models (COLMAP's names, ids and parameter lists).");
}

// As RegisterCamera: one chained definition per member.
void RegisterPose(py::module_& m) {
  py::class_<RelativePose>(
      m, "Pose",
      "A rigid motion named by its direction: cam1_from_cam0 maps a point of camera 0 to\n"
      "camera 1, X1 = R X0 + t. Relative poses from two views carry a unit t.\n"
      "Wherever a pose is expected, a 4 x 4 (or 3 x 4) [R | t] matrix is accepted too.")
      .def(py::init(&MakePose), py::arg("R") = py::none(), py::arg("t") = py::none(),
           "Pose(R=identity, t=zeros); R must be a rotation (|R^T R - I| <= 1e-5).")
      .def_static(
          "from_matrix", [](const py::object& T) { return FromMatrix(T, "T"); }, py::arg("T"),
          "From a 4 x 4 or 3 x 4 [R | t] matrix.")
      .def_static("identity",
                  [] {
                    RelativePose p;
                    p.t.setZero();
                    return p;
                  })
      .def_static(
          "read", [](const py::object& path) { return ReadPoseFile(PathArg(path, "path")); },
          py::arg("path"), "A pose file: 16 numbers, row-major 4 x 4 T_0to1 (the CLI's --gt-pose).")
      .def_property_readonly("R",
                             [](const RelativePose& p) { return ToArray(Eigen::MatrixXd(p.R)); })
      .def_property_readonly("t", [](const RelativePose& p) { return ToVector(p.t); })
      .def_property_readonly(
          "matrix", [](const RelativePose& p) { return ToArray(Eigen::MatrixXd(PoseMatrix(p))); },
          "4 x 4 [R | t; 0 0 0 1].")
      .def_property_readonly(
          "rotation_deg", [](const RelativePose& p) { return AngleDeg(p.R); },
          "Rotation angle in degrees.")
      .def_property_readonly(
          "quaternion",
          [](const RelativePose& p) {
            const Eigen::Quaterniond q(p.R);
            return ToVector(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
          },
          "Unit quaternion (w, x, y, z) of R.")
      .def(
          "inverse", [](const RelativePose& p) { return p.Inverse(); },
          "cam0_from_cam1 of cam1_from_cam0.")
      .def(
          "compose",
          [](const RelativePose& a, const RelativePose& b) {
            RelativePose c;
            c.R = a.R * b.R;
            c.t = a.R * b.t + a.t;
            return c;
          },
          py::arg("other"), "cam2_from_cam1.compose(cam1_from_cam0) = cam2_from_cam0 (also `@`).")
      .def("__matmul__",
           [](const RelativePose& a, const RelativePose& b) {
             RelativePose c;
             c.R = a.R * b.R;
             c.t = a.R * b.t + a.t;
             return c;
           })
      .def(
          "normalized",
          [](const RelativePose& p) {
            if (!(p.t.norm() > 0)) ThrowValue("normalized: the translation is zero");
            RelativePose q = p;
            q.t.normalize();
            return q;
          },
          "The same pose with |t| = 1.")
      .def(
          "transform",
          [](const RelativePose& p, const py::object& X) {
            Vec3List pts = Points3(X, "X");
            for (Eigen::Vector3d& x : pts) x = p.R * x + p.t;
            return ToArray(pts);
          },
          py::arg("X"), "R X + t for points X (N x 3).")
      .def(
          "__array__",
          [](const RelativePose& p, const py::object& dtype, const py::object&) {
            py::object T = ToArray(Eigen::MatrixXd(PoseMatrix(p)));
            return dtype.is_none() ? T : T.attr("astype")(dtype);
          },
          py::arg("dtype") = py::none(), py::arg("copy") = py::none(),
          "numpy.asarray(pose) is its 4 x 4 matrix (a new array).")
      .def("__repr__", &PoseRepr)
      .def("__eq__",
           [](const RelativePose& a, const py::object& b) {
             if (!py::isinstance<RelativePose>(b)) return false;
             const RelativePose o = b.cast<RelativePose>();
             return a.R == o.R && a.t == o.t;
           })
      .def(py::pickle(
          [](const RelativePose& p) {
            return py::make_tuple(ToArray(Eigen::MatrixXd(p.R)), ToVector(p.t));
          },
          [](const py::tuple& t) {
            if (t.size() != 2) throw std::runtime_error("Pose: bad pickle state");
            return MakePose(t[0], t[1]);
          }));
}

}  // namespace

Camera CameraArg(const py::handle& obj, const std::string& name) {
  if (py::isinstance<Camera>(obj)) return obj.cast<Camera>();
  if (obj.is_none()) ThrowType(name + ": expected a twoview.Camera or a 3 x 3 K matrix, got None");
  if (py::isinstance<py::str>(obj)) return Camera::FromString(obj.cast<std::string>(), name);
  return FromK(Matrix3(obj, name), 0, 0, name);
}

RelativePose PoseArg(const py::handle& obj, const std::string& name) {
  if (py::isinstance<RelativePose>(obj)) return obj.cast<RelativePose>();
  if (obj.is_none())
    ThrowType(name + ": expected a twoview.Pose or a 4 x 4 [R | t] matrix, got None");
  // A result that carries a pose (PoseResult, a synthetic scene, a dataset pair) stands for it.
  if (py::hasattr(obj, "pose") && py::isinstance<RelativePose>(obj.attr("pose")))
    return obj.attr("pose").cast<RelativePose>();
  return FromMatrix(obj, name);
}

py::object PoseObject(const RelativePose& pose) { return py::cast(pose); }

void RegisterCameras(py::module_& m) {
  RegisterCamera(m);
  RegisterPose(m);
}

}  // namespace twoview::python

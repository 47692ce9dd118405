// numpy <-> library types: point lists, small matrices, images and float maps.
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <opencv2/core.hpp>

#include "bindings.h"

namespace twoview::python {
namespace {

std::string ShapeText(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) s << ",";
  s << ")";
  return s.str();
}

std::string DtypeText(const py::array& a) { return py::str(a.dtype()); }

// Any array-like as an ndarray (lists too); TypeError when numpy cannot make one.
py::array AsArray(const py::handle& obj, const std::string& name, const std::string& expected) {
  if (obj.is_none()) ThrowType(name + ": expected " + expected + ", got None");
  py::array a;
  try {
    a = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a)
    ThrowType(name + ": expected " + expected + ", got " + std::string(py::str(py::type::of(obj))));
  return a;
}

// Real dtypes only (float, int, uint); bool, complex, object and strings are TypeErrors.
void RequireReal(const py::array& a, const std::string& name) {
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    ThrowType(name + ": expected a real-valued array, got dtype " + DtypeText(a));
}

// A C-contiguous float64 copy (or the array itself when it already is one).
py::array_t<double> AsDouble(const py::array& a) {
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

void RequireFinite(const double* p, size_t n, size_t per_row, const std::string& name) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) {
      if (per_row > 1)
        ThrowValue(name + ": non-finite value in row " + std::to_string(i / per_row));
      ThrowValue(name + ": non-finite value at index " + std::to_string(i));
    }
}

template <int D>
std::vector<Eigen::Matrix<double, D, 1>> Points(const py::handle& obj, const std::string& name) {
  const std::string expected = "an N x " + std::to_string(D) + " array";
  py::array a = AsArray(obj, name, expected);
  RequireReal(a, name);
  if (a.ndim() != 2 || a.shape(1) != D)
    ThrowValue(name + ": expected shape (N, " + std::to_string(D) + "), got " + ShapeText(a));
  const py::array_t<double> d = AsDouble(a);
  const size_t n = static_cast<size_t>(d.shape(0));
  RequireFinite(d.data(), n * D, D, name);
  std::vector<Eigen::Matrix<double, D, 1>> out(n);
  // Eigen's fixed vectors are D packed doubles, as the array's rows.
  static_assert(sizeof(Eigen::Matrix<double, D, 1>) == D * sizeof(double));
  if (n) std::memcpy(static_cast<void*>(out.data()), d.data(), n * D * sizeof(double));
  return out;
}

void FreeMat(void* p) { delete static_cast<cv::Mat*>(p); }

}  // namespace

void ThrowType(const std::string& message) { throw py::type_error(message); }
void ThrowValue(const std::string& message) { throw py::value_error(message); }

Vec2List Points2(const py::handle& obj, const std::string& name) { return Points<2>(obj, name); }
Vec3List Points3(const py::handle& obj, const std::string& name) { return Points<3>(obj, name); }

std::vector<double> Vector(const py::handle& obj, const std::string& name, long n) {
  const std::string expected =
      n < 0 ? "a 1-D array" : "an array of " + std::to_string(n) + " numbers";
  py::array a = AsArray(obj, name, expected);
  RequireReal(a, name);
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    ThrowValue(name + ": expected " + expected + ", got shape " + ShapeText(a));
  const py::array_t<double> d = AsDouble(a);
  RequireFinite(d.data(), d.size(), 1, name);
  return std::vector<double>(d.data(), d.data() + d.size());
}

Eigen::MatrixXd Matrix(const py::handle& obj, const std::string& name, int rows, int cols) {
  const std::string expected =
      "a " + std::to_string(rows) + " x " + std::to_string(cols) + " array";
  py::array a = AsArray(obj, name, expected);
  RequireReal(a, name);
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    ThrowValue(name + ": expected shape (" + std::to_string(rows) + ", " + std::to_string(cols) +
               "), got " + ShapeText(a));
  const py::array_t<double> d = AsDouble(a);
  RequireFinite(d.data(), d.size(), 1, name);
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = d.data()[r * cols + c];
  return m;
}

Eigen::Matrix3d Matrix3(const py::handle& obj, const std::string& name) {
  return Matrix(obj, name, 3, 3);
}

std::vector<int> Indices(const py::handle& obj, const std::string& name, size_t n) {
  py::array a = AsArray(
      obj, name, "a bool array of " + std::to_string(n) + " flags or an integer index array");
  if (a.ndim() != 1) ThrowValue(name + ": expected a 1-D array, got shape " + ShapeText(a));
  std::vector<int> idx;
  const char kind = a.dtype().kind();
  if (kind == 'b') {
    if (static_cast<size_t>(a.shape(0)) != n)
      ThrowValue(name + ": expected " + std::to_string(n) + " flags (one per match), got " +
                 std::to_string(a.shape(0)));
    const auto b = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(a);
    for (size_t i = 0; i < n; ++i)
      if (b.data()[i]) idx.push_back(static_cast<int>(i));
    return idx;
  }
  if (kind != 'i' && kind != 'u')
    ThrowType(name + ": expected bool flags or integer indices, got dtype " + DtypeText(a));
  const auto v = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  for (py::ssize_t i = 0; i < v.size(); ++i) {
    const long long k = v.data()[i];
    if (k < 0 || static_cast<size_t>(k) >= n)
      ThrowValue(name + ": index " + std::to_string(k) + " out of range for " + std::to_string(n) +
                 " matches");
    idx.push_back(static_cast<int>(k));
  }
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return idx;
}

py::array_t<double> ToArray(const Vec2List& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * 2 * sizeof(double));
  return a;
}

py::array_t<double> ToArray(const Vec3List& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * 3 * sizeof(double));
  return a;
}

py::array_t<double> ToArray(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(double));
  return a;
}

py::array_t<double> ToArray(const Eigen::MatrixXd& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  double* p = a.mutable_data();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) *p++ = m(r, c);
  return a;
}

py::array_t<double> ToVector(const Eigen::VectorXd& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_data()[i] = v[i];
  return a;
}

py::array_t<bool> ToBoolArray(const std::vector<char>& flags) {
  py::array_t<bool> a(static_cast<py::ssize_t>(flags.size()));
  for (size_t i = 0; i < flags.size(); ++i) a.mutable_data()[i] = flags[i] != 0;
  return a;
}

HeldMat Image8(const py::handle& obj, const std::string& name) {
  const std::string expected =
      "an image array (H x W or H x W x 1|3|4, uint8 BGR or float in [0, 1])";
  py::array a = AsArray(obj, name, expected);
  const int channels = a.ndim() == 2 ? 1 : a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 0;
  if (channels != 1 && channels != 3 && channels != 4)
    ThrowValue(name + ": expected an H x W or H x W x 1|3|4 image, got shape " + ShapeText(a));
  const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
  if (rows < 1 || cols < 1) ThrowValue(name + ": empty image, shape " + ShapeText(a));
  const char kind = a.dtype().kind();
  if (kind == 'u' && a.itemsize() == 1) {
    // In place: pixels must be packed (the row stride may be anything, e.g. a crop).
    const py::ssize_t col_stride = a.strides(1), row_stride = a.strides(0);
    const bool packed = (a.ndim() == 2 || a.strides(2) == 1) && col_stride == channels &&
                        row_stride >= static_cast<py::ssize_t>(cols) * channels;
    // Other layouts (img[:, :, ::-1], img[::2, ::2], a transpose) are copied.
    py::array held = a;
    if (!packed) held = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
    return {cv::Mat(rows, cols, CV_8UC(channels), const_cast<void*>(held.data()),
                    static_cast<size_t>(packed ? row_stride : cols * channels)),
            held};
  }
  if (kind != 'f') ThrowType(name + ": expected uint8 or float pixels, got dtype " + DtypeText(a));
  // float images in [0, 1] (PyTorch, scikit-image): scaled to 8 bits.
  const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  const float* p = f.data();
  float hi = 0;
  for (py::ssize_t i = 0; i < f.size(); ++i) {
    if (!std::isfinite(p[i])) ThrowValue(name + ": non-finite pixel value");
    if (p[i] < 0.0f || p[i] > 1.0f) hi = std::max(hi, std::abs(p[i]));
  }
  if (hi > 0)
    ThrowValue(name + ": float images must hold values in [0, 1], found " + std::to_string(hi) +
               " (pass uint8 for 0..255 images)");
  cv::Mat wrapped(rows, cols, CV_32FC(channels), const_cast<float*>(p));
  cv::Mat out;
  wrapped.convertTo(out, CV_8U, 255.0);  // rounds to nearest, saturates
  return {out, py::none()};
}

HeldMat FloatMap(const py::handle& obj, const std::string& name, int channels) {
  const std::string expected =
      channels == 1 ? "an H x W array" : "an H x W x " + std::to_string(channels) + " array";
  py::array a = AsArray(obj, name, expected);
  const bool shape_ok =
      (a.ndim() == 3 && a.shape(2) == channels) || (channels == 1 && a.ndim() == 2);
  if (!shape_ok) ThrowValue(name + ": expected " + expected + ", got shape " + ShapeText(a));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    ThrowType(name + ": expected float values, got dtype " + DtypeText(a));
  const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
  if (rows < 1 || cols < 1) ThrowValue(name + ": empty array, shape " + ShapeText(a));
  if (kind == 'f' && a.itemsize() == 4) {
    const py::ssize_t pixel = static_cast<py::ssize_t>(channels) * 4;
    const bool packed = (a.ndim() == 2 || a.strides(2) == 4) && a.strides(1) == pixel &&
                        a.strides(0) >= cols * pixel && a.strides(0) % 4 == 0;
    if (packed)
      return {cv::Mat(rows, cols, CV_32FC(channels), const_cast<void*>(a.data()),
                      static_cast<size_t>(a.strides(0))),
              a};
    // Other layouts (a strided view, a transpose) are copied below.
  }
  const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  return {cv::Mat(rows, cols, CV_32FC(channels), const_cast<float*>(f.data())).clone(), py::none()};
}

HeldMat FlowValues(const py::handle& obj, const std::string& name) {
  HeldMat m = FloatMap(obj, name, 2);
  bool half_unknown = false;
  for (int y = 0; y < m.mat.rows; ++y) {
    const cv::Vec2f* f = m.mat.ptr<cv::Vec2f>(y);
    for (int x = 0; x < m.mat.cols; ++x) {
      if (std::isinf(f[x][0]) || std::isinf(f[x][1]))
        ThrowValue(name + ": infinite value at pixel (x=" + std::to_string(x) +
                   ", y=" + std::to_string(y) + "); mark unknown flow with NaN");
      half_unknown = half_unknown || (std::isnan(f[x][0]) != std::isnan(f[x][1]));
    }
  }
  if (half_unknown) {  // unknown as a whole, as the flow files store it (a copy)
    cv::Mat whole = m.mat.clone();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    whole.forEach<cv::Vec2f>([nan](cv::Vec2f& f, const int*) {
      if (std::isnan(f[0]) || std::isnan(f[1])) f = cv::Vec2f(nan, nan);
    });
    m = {whole, py::none()};
  }
  return m;
}

HeldMat FiniteMap(const py::handle& obj, const std::string& name, const cv::Size& size,
                  const std::string& size_of) {
  HeldMat m = FloatMap(obj, name, 1);
  if (m.mat.size() != size)
    ThrowValue(name + ": size " + std::to_string(m.mat.cols) + "x" + std::to_string(m.mat.rows) +
               " differs from " + size_of + "'s (" + std::to_string(size.width) + "x" +
               std::to_string(size.height) + ")");
  for (int y = 0; y < m.mat.rows; ++y) {
    const float* p = m.mat.ptr<float>(y);
    for (int x = 0; x < m.mat.cols; ++x)
      if (!std::isfinite(p[x]))
        ThrowValue(name + ": non-finite value at pixel (x=" + std::to_string(x) +
                   ", y=" + std::to_string(y) + ")");
  }
  return m;
}

py::object ToNumpy(const cv::Mat& mat) {
  if (mat.empty()) return py::none();
  std::string format;
  size_t item = 0;
  switch (mat.depth()) {
    case CV_8U:
      format = py::format_descriptor<uint8_t>::format(), item = 1;
      break;
    case CV_16U:
      format = py::format_descriptor<uint16_t>::format(), item = 2;
      break;
    case CV_32S:
      format = py::format_descriptor<int32_t>::format(), item = 4;
      break;
    case CV_32F:
      format = py::format_descriptor<float>::format(), item = 4;
      break;
    case CV_64F:
      format = py::format_descriptor<double>::format(), item = 8;
      break;
    default:
      throw std::runtime_error("unsupported cv::Mat depth " + std::to_string(mat.depth()));
  }
  auto* owner = new cv::Mat(mat);  // shares the pixels; freed with the array
  py::capsule capsule(owner, FreeMat);
  const int ch = mat.channels();
  std::vector<py::ssize_t> shape = {mat.rows, mat.cols},
                           strides = {static_cast<py::ssize_t>(mat.step[0]),
                                      static_cast<py::ssize_t>(item * ch)};
  if (ch > 1) {
    shape.push_back(ch);
    strides.push_back(static_cast<py::ssize_t>(item));
  }
  return py::array(py::dtype(format), shape, strides, owner->data, capsule);
}

std::string PathArg(const py::handle& obj, const std::string& name) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::hasattr(obj, "__fspath__")) return py::str(py::module_::import("os").attr("fspath")(obj));
  ThrowType(name + ": expected a path (str or os.PathLike), got " +
            std::string(py::str(py::type::of(obj))));
}

py::dict ToDict(const std::map<std::string, double>& values) {
  py::dict d;
  for (const auto& [k, v] : values) d[py::str(k)] = v;
  return d;
}

py::object JsonLoads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

std::string JsonDumps(const py::handle& obj) {
  try {
    return py::str(py::module_::import("json").attr("dumps")(obj));
  } catch (const py::error_already_set& e) {
    ThrowType(std::string("not JSON-serializable: ") + e.what());
  }
}

}  // namespace twoview::python

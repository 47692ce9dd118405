#include "experiments/datasets/demon_h5.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <hdf5.h>
#include <lz4.h>
#include <webp/decode.h>

namespace twoview::datasets {
namespace {

// An HDF5 identifier closed by its own function when it goes out of scope.
class Id {
 public:
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

herr_t CollectName(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

size_t ElementCount(hid_t space) {
  const int ndims = H5Sget_simple_extent_ndims(space);
  if (ndims < 0) return 0;
  std::vector<hsize_t> dims(static_cast<size_t>(ndims));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  size_t n = 1;
  for (hsize_t d : dims) n *= static_cast<size_t>(d);
  return n;
}

}  // namespace

H5File::H5File(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr dumps
  if (!std::filesystem::is_regular_file(path))
    throw std::invalid_argument("DeMoN file " + path + ": does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw std::invalid_argument("DeMoN file " + path + ": not an HDF5 file (or unreadable)");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw std::invalid_argument("DeMoN file " + path + ": cannot open");
}

H5File::~H5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void H5File::Fail(const std::string& object, const std::string& why) const {
  throw std::invalid_argument("DeMoN file " + path_ + ": " + object + ": " + why);
}

bool H5File::Exists(const std::string& object) const {
  // Every prefix must exist before H5Lexists may be asked about the next component.
  size_t pos = 0;
  while ((pos = object.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file_, object.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_, object.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> H5File::Groups(const std::string& group) const {
  const Id g(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) Fail(group, "no such group");
  std::vector<std::string> names, groups;
  hsize_t index = 0;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &index, CollectName, &names) < 0)
    Fail(group, "cannot list");
  for (const std::string& n : names) {
    const Id o(H5Oopen(g.get(), n.c_str(), H5P_DEFAULT), H5Oclose);
    if (o.ok() && H5Iget_type(o.get()) == H5I_GROUP) groups.push_back(n);
  }
  std::sort(groups.begin(), groups.end());
  return groups;
}

bool H5File::HasAttribute(const std::string& object, const std::string& name) const {
  return Exists(object) && H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string H5File::StringAttribute(const std::string& object, const std::string& name) const {
  if (!HasAttribute(object, name)) Fail(object, "no attribute '" + name + "'");
  const Id a(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
  const Id type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    Fail(object, "attribute '" + name + "' is not a string");
  std::string value;
  if (H5Tis_variable_str(type.get()) > 0) {
    const Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* text = nullptr;
    if (H5Aread(a.get(), mem.get(), &text) < 0 || !text)
      Fail(object, "cannot read attribute '" + name + "'");
    value = text;
    H5free_memory(text);
  } else {
    std::string buf(H5Tget_size(type.get()), '\0');
    if (H5Aread(a.get(), type.get(), buf.data()) < 0)
      Fail(object, "cannot read attribute '" + name + "'");
    value = buf.substr(0, buf.find('\0'));
  }
  return value;
}

std::vector<long long> H5File::IntAttribute(const std::string& object,
                                            const std::string& name) const {
  if (!HasAttribute(object, name)) Fail(object, "no attribute '" + name + "'");
  const Id a(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
  const Id type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER)
    Fail(object, "attribute '" + name + "' is not an integer array");
  const Id space(H5Aget_space(a.get()), H5Sclose);
  std::vector<long long> v(std::max<size_t>(1, ElementCount(space.get())));
  if (H5Aread(a.get(), H5T_NATIVE_LLONG, v.data()) < 0)
    Fail(object, "cannot read attribute '" + name + "'");
  return v;
}

std::vector<unsigned char> H5File::ReadBytes(const std::string& dataset) const {
  if (!Exists(dataset)) Fail(dataset, "missing");
  const Id d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) Fail(dataset, "not a dataset");
  const Id type(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER || H5Tget_size(type.get()) != 1)
    Fail(dataset, "expected a 1-D array of bytes (int8/uint8)");
  const Id space(H5Dget_space(d.get()), H5Sclose);
  std::vector<unsigned char> v(ElementCount(space.get()));
  // Read as stored: converting DeMoN's int8 to uint8 would clamp the negative bytes to 0.
  const Id native(H5Tget_native_type(type.get(), H5T_DIR_ASCEND), H5Tclose);
  if (!v.empty() && H5Dread(d.get(), native.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    Fail(dataset, "read failed");
  return v;
}

std::vector<double> H5File::ReadDoubles(const std::string& dataset) const {
  if (!Exists(dataset)) Fail(dataset, "missing");
  const Id d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) Fail(dataset, "not a dataset");
  const Id type(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT) Fail(dataset, "expected floating-point numbers");
  const Id space(H5Dget_space(d.get()), H5Sclose);
  std::vector<double> v(ElementCount(space.get()));
  if (!v.empty() &&
      H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    Fail(dataset, "read failed");
  return v;
}

cv::Mat DecodeWebp(const std::vector<unsigned char>& bytes, const std::string& what) {
  // libwebp with the options of DeMoN's reader (bypass_filtering, no_fancy_upsampling), so
  // that lossy images decode to the same pixels as there.
  WebPDecoderConfig config;
  if (!WebPInitDecoderConfig(&config) ||
      WebPGetFeatures(bytes.data(), bytes.size(), &config.input) != VP8_STATUS_OK ||
      config.input.width <= 0 || config.input.height <= 0)
    throw std::invalid_argument(what + ": cannot decode the WebP image");
  cv::Mat image(config.input.height, config.input.width, CV_8UC3);
  config.options.bypass_filtering = 1;
  config.options.no_fancy_upsampling = 1;
  config.output.colorspace = MODE_BGR;
  config.output.u.RGBA.rgba = image.data;
  config.output.u.RGBA.stride = static_cast<int>(image.step);
  config.output.u.RGBA.size = image.total() * 3;
  config.output.is_external_memory = 1;
  const VP8StatusCode status = WebPDecode(bytes.data(), bytes.size(), &config);
  WebPFreeDecBuffer(&config.output);
  if (status != VP8_STATUS_OK) throw std::invalid_argument(what + ": cannot decode the WebP image");
  return image;
}

cv::Mat DecodeLz4HalfDepth(const std::vector<unsigned char>& bytes, int width, int height,
                           const std::string& what) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument(what + ": depth extents must be positive");
  cv::Mat half(height, width, CV_16F);
  const int capacity = width * height * 2;
  const int n = bytes.empty() ? -1
                              : LZ4_decompress_safe(reinterpret_cast<const char*>(bytes.data()),
                                                    reinterpret_cast<char*>(half.data),
                                                    static_cast<int>(bytes.size()), capacity);
  if (n != capacity)
    throw std::invalid_argument(what + ": the LZ4 block does not decompress to " +
                                std::to_string(height) + " x " + std::to_string(width) +
                                " float16 values" +
                                (n < 0 ? " (corrupt)" : " (" + std::to_string(n) + " bytes)"));
  cv::Mat depth;
  half.convertTo(depth, CV_32F);
  return depth;
}

}  // namespace twoview::datasets

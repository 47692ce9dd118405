// Dataset list files: SuperGlue/ScanNet pairs lists, generic lists, KITTI calibration, TUM
// rgb.txt + groundtruth.txt, Strecha .camera files, and dataset entries of a config. The
// first byte picks the reader; for two-file readers the input is split at the first '|'.
#include <filesystem>

#include "experiments/datasets/dataset.h"
#include "experiments/datasets/readers.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace twoview;
  if (size < 1) return 0;
  const std::string text = fuzz::Text(data + 1, size - 1);
  const size_t bar = text.find('|');
  const std::string first = text.substr(0, bar),
                    second = bar == std::string::npos ? "" : text.substr(bar + 1);
  const auto file = [](const std::string& name, const std::string& s) {
    return fuzz::WriteInput(name, reinterpret_cast<const uint8_t*>(s.data()), s.size());
  };
  const std::string dir = fuzz::ScratchFolder();
  switch (data[0] % 6) {
    case 0:
      fuzz::ExpectOnlyInputErrors([&] { datasets::ReadPairsList({file("pairs.txt", text), dir}); });
      break;
    case 1:
      fuzz::ExpectOnlyInputErrors([&] {
        datasets::ReadGenericList({file("list.txt", text), dir});
      });
      break;
    case 2:
      fuzz::ExpectOnlyInputErrors(
          [&] { datasets::ReadKittiProjection(file("calib.txt", text), data[0] / 6 % 4); });
      break;
    case 3: {
      datasets::TumOptions o;
      o.path = dir;
      o.rgb = file("rgb.txt", first);
      o.groundtruth = file("groundtruth.txt", second);
      o.depth = "none";
      o.intrinsics = "fr1";
      fuzz::ExpectOnlyInputErrors([&] { datasets::ReadTumRgbd(o); });
      break;
    }
    case 4: {
      const std::string cams = dir + "/cams";
      std::filesystem::create_directories(cams);
      file("cams/a.png.camera", first);
      file("cams/b.png.camera", second);
      datasets::StrechaOptions o;
      o.path = dir;
      o.cameras = "cams";
      fuzz::ExpectOnlyInputErrors([&] { datasets::ReadStrecha(o); });
      break;
    }
    default:
      fuzz::ExpectOnlyInputErrors([&] {
        const nlohmann::json entry =
            nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
        if (entry.is_discarded() || !entry.is_object()) return;
        // Only types that read no more than the files above (no folder scans of the host); a
        // "type" that is not a string goes to the reader too, which must reject it.
        const auto it = entry.find("type");
        const bool named = it != entry.end() && it->is_string();
        const std::string type = named ? it->get<std::string>() : "";
        if (!named || type == "synthetic" || type == "list" || type == "pairs")
          LoadDataset(entry, dir);
      });
  }
  return 0;
}

// COLMAP SQLite databases (as the COLMAP baselines read them back): every table reader.
#include "baselines/colmap/colmap_database.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace twoview;
  const std::string path = fuzz::WriteInput("in.db", data, size);
  fuzz::ExpectOnlyInputErrors([&] {
    ColmapDatabase db(path, false);
    for (const ColmapCamera& c : db.ReadCameras())
      fuzz::ExpectOnlyInputErrors([&] { c.ToCamera(); });
    const std::vector<ColmapImage> images = db.ReadImages();
    for (size_t i = 0; i < images.size() && i < 8; ++i) {
      fuzz::ExpectOnlyInputErrors([&] { db.ReadKeypoints(images[i].image_id); });
      try {  // documented: std::runtime_error when absent (a name with a NUL byte reads back cut)
        fuzz::ExpectOnlyInputErrors([&] { db.ReadImageByName(images[i].name); });
      } catch (const std::runtime_error&) {
      }
      for (size_t j = 0; j < images.size() && j < 8; ++j) {
        if (i == j) continue;
        fuzz::ExpectOnlyInputErrors(
            [&] { db.ReadMatches(images[i].image_id, images[j].image_id); });
        fuzz::ExpectOnlyInputErrors(
            [&] { db.ReadTwoViewGeometry(images[i].image_id, images[j].image_id); });
      }
    }
  });
  return 0;
}

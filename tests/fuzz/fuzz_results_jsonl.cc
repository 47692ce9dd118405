// Study results files (JSONL): the report's reader, grouping and every table format, the
// resume reader, and chaining into a trajectory (eval-trajectory --results).
#include "experiments/reports/report_table.h"
#include "experiments/studies/study_output.h"
#include "experiments/studies/study_trajectory.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace twoview;
  const std::string path = fuzz::WriteInput("in.jsonl", data, size);
  fuzz::ExpectOnlyInputErrors([&] {
    const std::vector<nlohmann::json> lines = ReadResultLines({path});
    for (const auto& group_by :
         std::vector<std::vector<std::string>>{{"dataset", "method"}, {"params.mask", "status"}}) {
      const auto groups = SummarizeResults(lines, group_by);
      for (const char* format : {"md", "latex", "csv"}) {
        ReportOptions o;
        o.format = format;
        o.group_by = group_by;
        o.columns = {"rot", "trans", "auc5", "fail", "time", "n", "absrel", "a1", "cover", "d1"};
        FormatReport(groups, o);
      }
    }
    if (!lines.empty()) {
      fuzz::ExpectOnlyInputErrors([&] {
        ChainStudyResults(lines, GroupField(lines[0], "dataset"), GroupField(lines[0], "method"),
                          size % 2);
      });
    }
  });
  fuzz::ExpectOnlyInputErrors([&] { ReadFinishedResults(path); });
  return 0;
}

// Text of paired comparisons (report_compare.h): Markdown, LaTeX booktabs and CSV.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "experiments/reports/report_compare.h"

namespace twoview {
namespace {

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

std::string Latex(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("_&%#${}").find(c) != std::string::npos) out += '\\';
    if (c == '~' || c == '^' || c == '\\')
      out += c == '~'   ? "\\textasciitilde{}"
             : c == '^' ? "\\textasciicircum{}"
                        : "\\textbackslash{}";
    else
      out += c;
  }
  return out;
}

std::string Csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string CsvNumber(double v) {
  return std::isnan(v) ? "" : std::isinf(v) ? (v > 0 ? "inf" : "-inf") : Format("%.6g", v);
}

std::string DeltaAuc(const PairedComparison& c, size_t k) {
  std::string t = Format("%+.2f", c.auc_diff[k]);
  if (!c.auc_diff_interval.empty())
    t += " [" + Format("%.2f", c.auc_diff_interval[k].lo) + ", " +
         Format("%.2f", c.auc_diff_interval[k].hi) + "]";
  return t;
}

bool IsDepth(const std::vector<PairedComparison>& comparisons) {
  return !comparisons.empty() && comparisons.front().metric == "abs_rel";
}

std::string DeltaMean(const PairedComparison& c) {
  std::string t = Format("%+.4f", c.mean_diff);
  if (!c.mean_diff_interval.empty())
    t += " [" + Format("%.4f", c.mean_diff_interval[0].lo) + ", " +
         Format("%.4f", c.mean_diff_interval[0].hi) + "]";
  return t;
}

// The text cells of a row, in the header's order.
std::vector<std::string> Cells(const PairedComparison& c, bool holm) {
  const bool depth = c.metric == "abs_rel";
  std::vector<std::string> cells = {c.dataset,
                                    c.a,
                                    c.b,
                                    std::to_string(c.error_a.size()),
                                    std::to_string(c.wins),
                                    std::to_string(c.ties),
                                    std::to_string(c.losses),
                                    Format(depth ? "%+.4f" : "%+.3f", c.median_difference_deg)};
  if (depth) {
    cells.push_back(std::to_string(c.evaluated));
    cells.push_back(DeltaMean(c));
  }
  for (size_t k = 0; k < c.auc_diff.size(); ++k) cells.push_back(DeltaAuc(c, k));
  cells.push_back(Format("%.3g", c.wilcoxon.p_value));
  if (holm) cells.push_back(Format("%.3g", c.p_adjusted));
  cells.push_back(c.verdict);
  return cells;
}

std::vector<std::string> Header(const CompareOptions& o, bool holm, bool latex, bool depth) {
  const std::string unit = depth ? "(Abs Rel)" : "(deg)";
  std::vector<std::string> h = {
      "dataset", "A",    "B",      "pairs",
      "A wins",  "ties", "B wins", (latex ? "median A$-$B " : "median A-B ") + unit};
  if (depth) {
    h.push_back("both evaluated");
    h.push_back(latex ? "$\\Delta$ mean Abs Rel" : "Δ mean Abs Rel");
  } else {
    for (double t : o.thresholds)
      h.push_back((latex ? "$\\Delta$AUC@" : "ΔAUC@") + Format("%g", t));
  }
  h.push_back("p");
  if (holm) h.push_back("p (Holm)");
  h.push_back("verdict");
  return h;
}

std::string Note(const CompareOptions& o, bool holm, bool latex, bool depth) {
  const std::string pct = latex ? "\\,\\%" : " %";
  const std::string delta = depth ? (latex ? "$\\Delta$ mean Abs Rel" : "Δ mean Abs Rel")
                                  : (latex ? "$\\Delta$AUC" : "ΔAUC");
  std::string s =
      depth ? "A - B per pair: Abs Rel on every ground-truth pixel, a failed job counted as "
              "infinite (both failed: a tie); a tie: |A - B| <= " +
                  Format("%g", o.tie_tolerance_deg) + ". " + delta +
                  ": mean A - mean B over the pairs both evaluated"
            : "A - B per pair: pose error max(R, min(t, 180 - t)) in deg, a failure counted "
              "as 180 deg; a tie: |A - B| <= " +
                  Format("%g", o.tie_tolerance_deg) + " deg. " + delta + ": A - B in points";
  if (o.bootstrap.ci_percent > 0)
    s += ", in brackets its " + Format("%g", o.bootstrap.ci_percent) + pct +
         " paired-bootstrap interval over " + std::string(depth ? "those" : "the common") +
         " pairs (" + std::to_string(o.bootstrap.resamples) + " resamples, seed " +
         std::to_string(o.bootstrap.seed) + ")";
  s += ". p: two-sided Wilcoxon signed-rank test (ties dropped; exact for up to 25 pairs "
       "without tied ranks, else the normal approximation)";
  if (holm) s += ", Holm-adjusted over the methods compared with B within each dataset";
  s += ". Verdict: better when p" + std::string(holm ? " (Holm)" : "") + " < " +
       Format("%g", o.alpha) + ".";
  if (!latex) return s;
  // Text-mode LaTeX prints < and | as other glyphs.
  std::string escaped;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 2, "<=") == 0) {
      escaped += "$\\le$";
      ++i;
    } else if (s[i] == '<' || s[i] == '|') {
      escaped += std::string("$") + s[i] + "$";
    } else {
      escaped += s[i];
    }
  }
  return escaped;
}

}  // namespace

std::string FormatComparisons(const std::vector<PairedComparison>& comparisons,
                              const CompareOptions& o, const std::string& format, bool holm) {
  std::ostringstream out;
  const bool depth = IsDepth(comparisons);
  if (format == "csv") {
    out << "dataset,a,b,pairs,wins,ties,losses,"
        << (depth ? "median_difference" : "median_difference_deg");
    if (depth) {
      out << ",evaluated,mean_a,mean_b,mean_diff";
      if (o.bootstrap.ci_percent > 0) out << ",mean_diff_lo,mean_diff_hi";
    }
    for (double t : depth ? std::vector<double>() : o.thresholds) {
      const std::string k = "auc" + Format("%g", t);
      out << "," << k << "_a," << k << "_b," << k << "_diff";
      if (o.bootstrap.ci_percent > 0) out << "," << k << "_diff_lo," << k << "_diff_hi";
    }
    out << ",wilcoxon_n,wilcoxon_statistic,p_value,p_holm,exact,verdict";
    if (o.bootstrap.ci_percent > 0) out << ",ci_percent,bootstrap,bootstrap_seed";
    out << "\n";
    for (const PairedComparison& c : comparisons) {
      out << Csv(c.dataset) << "," << Csv(c.a) << "," << Csv(c.b) << "," << c.error_a.size() << ","
          << c.wins << "," << c.ties << "," << c.losses << ","
          << CsvNumber(c.median_difference_deg);
      if (depth) {
        out << "," << c.evaluated << "," << CsvNumber(c.mean_a) << "," << CsvNumber(c.mean_b) << ","
            << CsvNumber(c.mean_diff);
        if (o.bootstrap.ci_percent > 0)
          out << "," << (c.mean_diff_interval.empty() ? "" : CsvNumber(c.mean_diff_interval[0].lo))
              << "," << (c.mean_diff_interval.empty() ? "" : CsvNumber(c.mean_diff_interval[0].hi));
      }
      for (size_t k = 0; k < c.auc_diff.size(); ++k) {
        out << "," << CsvNumber(c.auc_a[k]) << "," << CsvNumber(c.auc_b[k]) << ","
            << CsvNumber(c.auc_diff[k]);
        if (!c.auc_diff_interval.empty())
          out << "," << CsvNumber(c.auc_diff_interval[k].lo) << ","
              << CsvNumber(c.auc_diff_interval[k].hi);
      }
      out << "," << c.wilcoxon.n << "," << CsvNumber(c.wilcoxon.statistic) << ","
          << CsvNumber(c.wilcoxon.p_value) << "," << CsvNumber(c.p_adjusted) << ","
          << (c.wilcoxon.exact ? "true" : "false") << "," << Csv(c.verdict);
      if (o.bootstrap.ci_percent > 0)
        out << "," << CsvNumber(o.bootstrap.ci_percent) << "," << o.bootstrap.resamples << ","
            << o.bootstrap.seed;
      out << "\n";
    }
    return out.str();
  }
  if (format == "md") {
    const std::vector<std::string> header = Header(o, holm, false, depth);
    out << "|";
    for (const std::string& h : header) out << " " << h << " |";
    out << "\n|";
    for (size_t i = 0; i < header.size(); ++i)
      out << (i < 3 || i + 1 == header.size() ? "---|" : "---:|");
    out << "\n";
    for (const PairedComparison& c : comparisons) {
      out << "|";
      for (const std::string& cell : Cells(c, holm)) out << " " << cell << " |";
      out << "\n";
    }
    out << "\n" << Note(o, holm, false, depth) << "\n";
    return out.str();
  }
  if (format != "latex")
    throw std::invalid_argument("unknown report format '" + format + "' (md|latex|csv)");
  const std::vector<std::string> header = Header(o, holm, true, depth);
  out << "\\begin{table}[t]\n\\centering\n\\begin{tabular}{lll"
      << std::string(header.size() - 4, 'r') << "l}\n\\toprule\n";
  for (size_t i = 0; i < header.size(); ++i) out << (i ? " & " : "") << header[i];
  out << " \\\\\n\\midrule\n";
  for (const PairedComparison& c : comparisons) {
    const std::vector<std::string> cells = Cells(c, holm);
    for (size_t i = 0; i < cells.size(); ++i) out << (i ? " & " : "") << Latex(cells[i]);
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\par\\smallskip{\\footnotesize "
      << Note(o, holm, true, depth) << "}\n\\end{table}\n";
  return out.str();
}

}  // namespace twoview

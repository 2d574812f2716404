#pragma once
// What `asvnav filter` and `asvnav smooth` share: the pipeline's options from the command's
// files, the layout of estimates.csv, and the truth of simulated recordings with the error
// statistics against it.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "asvnav/core/types.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/numeric_table.h"
#include "asvnav/io/pipeline_config.h"
#include "asvnav/io/recording.h"
#include "asvnav/nav/pipeline.h"

namespace asvnav::app {

// The pipeline's files, options and recording source (io/pipeline_config.h).
using io::pipeline_options;
using io::PipelineFiles;
using io::RecordingSource;

/// The head of config.used.yaml: the command, the recording and the files used.
std::string config_used_header(const std::string& command, const std::string& recording,
                               const PipelineFiles& files);

// Layout of one estimates.csv row (and of the rows handed to the output thread).
inline constexpr std::size_t kColT = 0, kColEta = 1, kColCf = 32, kColHeave = 35, kRow = 36;

/// The columns of estimates.csv, in the order of the rows (kRow values, kColCf the first
/// complementary filter column).
std::vector<std::string> estimate_columns();

// Truth rows (t, eta) from truth.csv (columns t_s, x_n_m, ..., psi_rad first): the table's own
// columns, not copies (copies would first-touch as much fresh memory again).
struct Truth {
  std::optional<io::NumericTable> tab;
  std::size_t rows() const { return tab ? tab->rows() : 0; }
  const std::vector<double>& col(std::size_t k) const { return tab->column(index[k]); }
  std::array<std::size_t, 7> index{}; ///< of t_s, x_n_m, ..., psi_rad in the table
};

/// The truth file of a simulated recording (strict: a missing column, a non-numeric or
/// non-finite cell, or a time that does not increase is a FileError naming the file and line).
Truth read_truth(const std::string& path);

/// Truth eta at time t by linear interpolation (angles through wrap_angle); false outside.
/// `hint` carries the row between calls: increasing times step on, earlier ones search.
bool truth_at(const Truth& tr, double t, Vector6d& out, std::size_t& hint);

/// Linear interpolation between order statistics; NaN for an empty vector.
double percentile(std::vector<double> v, double p);
/// Root mean square; NaN for an empty vector.
double rmse(const std::vector<double>& v);

} // namespace asvnav::app

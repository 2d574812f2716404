#pragma once
// What the EKF and the INS do alike with a GNSS epoch before their updates: which parts are
// usable, and the noise R of each part (the receiver's GST sigmas where it sends them, else the
// configured table of EkfOptions).
#include <cstdint>
#include <optional>

#include "asvnav/filter/options.h"
#include "asvnav/filter/types.h"

namespace asvnav::filter {

/// A fix of at least EkfOptions::gnss_min_quality.
bool gnss_fix_usable(const GnssMeasurement& m, const EkfOptions& o);

/// Adds one to `member` of the channel counters of each part `m` has.
void count_gnss_parts(const GnssMeasurement& m, std::uint64_t ChannelCounters::*member,
                      Counters& c);

/// The checks an estimator makes on a GNSS epoch before its updates: counts its parts as
/// received, rejects an epoch not later than the last one (`last_t_ns`, then set to this one's;
/// kRejectedTime, counted) and drops the parts that cannot be used (usable_gnss_parts;
/// kRejectedInvalid when none is left). The usable epoch, or nullopt with the reason in `why`.
std::optional<GnssMeasurement> admit_gnss_epoch(const GnssMeasurement& m, const EkfOptions& o,
                                                std::optional<TimeNs>& last_t_ns, Counters& c,
                                                Status& why);

/// `m` with every part that cannot be used dropped (has_* false): position and velocity
/// without a usable fix or with a NaN, a heading that is NaN or beyond 4 pi. Counts each
/// dropped part as rejected_invalid, and an epoch without a usable fix in gnss_no_fix.
GnssMeasurement usable_gnss_parts(const GnssMeasurement& m, const EkfOptions& o, Counters& c);

/// Variances of the position's north, east and down [m^2]: the receiver's GST sigmas (bounded
/// below by EkfOptions::gnss_min_sigma_m) or the fix quality's row of the table.
Vector3d gnss_position_variance(const GnssMeasurement& m, const EkfOptions& o);
/// Variance of the heading [rad^2].
double gnss_heading_variance(const GnssMeasurement& m, const EkfOptions& o);
/// Variance of each horizontal velocity component [m^2/s^2].
double gnss_velocity_variance(const GnssMeasurement& m, const EkfOptions& o);

} // namespace asvnav::filter
